# the Python module, tested through python3 against the cfgail binary's own results
add_test(NAME PythonModuleTest.MatchesTheCommandLine
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/module_test.py $<TARGET_FILE:cfgail>)
set_tests_properties(PythonModuleTest.MatchesTheCommandLine PROPERTIES
                     LABELS env TIMEOUT 300 ENVIRONMENT PYTHONPATH=${CMAKE_BINARY_DIR}/python)
# the module beside the real Gymnasium and Minari, in the pinned .venv that scripts/setup.sh makes
add_test(NAME PythonStackTest.GymnasiumEnvsAndMinariDatasets
         COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.py
                 $<TARGET_FILE:cfgail>)
set_tests_properties(PythonStackTest.GymnasiumEnvsAndMinariDatasets PROPERTIES
                     LABELS env TIMEOUT 300 ENVIRONMENT PYTHONPATH=${CMAKE_BINARY_DIR}/python)
# `pip install .` into a fresh venv: the wheel builds (in build/wheel/, incrementally), installs
# and imports from elsewhere
add_test(NAME PythonInstallTest.PipInstallIntoAFreshVenv
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(PythonInstallTest.PipInstallIntoAFreshVenv PROPERTIES
                     LABELS env TIMEOUT 2400)
