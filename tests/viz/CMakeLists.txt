cfgail_test(viz_test LABEL env SOURCES renderer_test.cc episode_video_test.cc DEPS cfgail_viz)
