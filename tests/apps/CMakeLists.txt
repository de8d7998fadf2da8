cfgail_test(cli_test LABEL unit SOURCES cli_test.cc DEPS cfgail_core TIMEOUT 600)
target_compile_definitions(cli_test PRIVATE CFGAIL_BINARY="$<TARGET_FILE:cfgail>")
add_dependencies(cli_test cfgail)
