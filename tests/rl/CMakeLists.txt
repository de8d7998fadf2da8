cfgail_test(rl_test LABEL unit SOURCES replay_buffer_test.cc ddpg_test.cc DEPS cfgail_rl)
