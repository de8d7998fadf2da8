# cfgail_library(NAME SOURCES ... DEPS ...): one static library per module, headers under src/.
function(cfgail_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_property(TARGET ${name} PROPERTY JOB_POOL_COMPILE heavy)
  # position-independent, so that the Python module (python/) can link every module in
  set_property(TARGET ${name} PROPERTY POSITION_INDEPENDENT_CODE ON)
endfunction()

# cfgail_test(NAME LABEL label SOURCES ... DEPS ...): a gtest binary whose cases ctest lists one by one.
function(cfgail_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CFGAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CFGAIL_PYTHON="${CFGAIL_PYTHON}")
  set_property(TARGET ${name} PROPERTY JOB_POOL_COMPILE heavy)
  # a test that skips itself (GTEST_SKIP, e.g. bf16 where the CPU emulates it) shows as skipped
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# cfgail_embed(VAR FILE OUT): write OUT, a C++ file defining `const char* VAR` with FILE's text.
function(cfgail_embed var file out)
  file(READ ${file} text)
  file(WRITE ${out}.tmp "// generated from ${file}; do not edit\nextern const char* const ${var};\nconst char* const ${var} = R\"cfgail_asset(${text})cfgail_asset\";\n")
  configure_file(${out}.tmp ${out} COPYONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endfunction()
