cfgail_test(viz_test LABEL env SOURCES renderer_test.cc episode_video_test.cc DEPS cfgail_viz)
cfgail_test(render_cli_test LABEL env SOURCES render_cli_test.cc DEPS cfgail_viz TIMEOUT 600)
target_compile_definitions(render_cli_test PRIVATE CFGAIL_BINARY="$<TARGET_FILE:cfgail>")
add_dependencies(render_cli_test cfgail)
