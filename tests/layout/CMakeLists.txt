# the module boundaries: the include graph of src/cfgail is its link graph (no cycles)
add_test(NAME ModuleIncludesTest.EveryIncludeFollowsTheLinkGraph
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/module_includes_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(ModuleIncludesTest.EveryIncludeFollowsTheLinkGraph PROPERTIES LABELS unit)

# the shape of the C++ code: as clang-format writes it (.clang-format), no function over 60 lines
find_program(CFGAIL_CLANG_FORMAT NAMES clang-format clang-format-14)
if(NOT CFGAIL_CLANG_FORMAT)
  set(CFGAIL_CLANG_FORMAT clang-format)  # the test then says that scripts/setup.sh installs it
endif()
add_test(NAME CodeShapeTest.FormattedAndNoLongFunctions
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/code_shape_test.py
                 ${PROJECT_SOURCE_DIR} ${CFGAIL_CLANG_FORMAT})
set_tests_properties(CodeShapeTest.FormattedAndNoLongFunctions PROPERTIES LABELS unit)

# the docs name the modules there are: README.md's Layout and docs/architecture.md's module table
add_test(NAME ModuleDocsTest.ReadmeAndArchitectureNameEveryModule
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/module_docs_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(ModuleDocsTest.ReadmeAndArchitectureNameEveryModule PROPERTIES LABELS unit)
