# the Python module `cfgail` (pybind11): build/python/cfgail/ holds __init__.py (spaces, make) and
# the native _cfgail (envs with rendering, experts, datasets, trained policies); PYTHONPATH=build/python imports it.
# the suite's Python, or under `pip install .` the Python that builds the wheel
if(CFGAIL_PYTHON_ONLY)
  set(PYBIND11_FINDPYTHON ON)
else()
  set(PYTHON_EXECUTABLE ${CFGAIL_PYTHON})
endif()
find_package(pybind11 REQUIRED CONFIG)
pybind11_add_module(cfgail_python MODULE NO_EXTRAS
  module.cc arrays.cc env_bindings.cc expert_bindings.cc data_bindings.cc policy_bindings.cc)
target_include_directories(cfgail_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cfgail_python PRIVATE cfgail_eval cfgail_viz)
target_compile_options(cfgail_python PRIVATE -Wall -Wextra)
set_target_properties(cfgail_python PROPERTIES OUTPUT_NAME _cfgail
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/cfgail
                      JOB_POOL_COMPILE heavy)
configure_file(cfgail/__init__.py ${CMAKE_BINARY_DIR}/python/cfgail/__init__.py COPYONLY)
configure_file(cfgail/gymnasium_env.py ${CMAKE_BINARY_DIR}/python/cfgail/gymnasium_env.py COPYONLY)
# `pip install .`: the package cfgail/ of the wheel
install(TARGETS cfgail_python LIBRARY DESTINATION cfgail)
install(FILES cfgail/__init__.py cfgail/gymnasium_env.py DESTINATION cfgail)
