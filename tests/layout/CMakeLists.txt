# the module boundaries: the include graph of src/cfgail is its link graph (no cycles)
add_test(NAME ModuleIncludesTest.EveryIncludeFollowsTheLinkGraph
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/module_includes_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(ModuleIncludesTest.EveryIncludeFollowsTheLinkGraph PROPERTIES LABELS unit)
