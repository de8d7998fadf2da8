cfgail_test(rl_test LABEL unit SOURCES replay_buffer_test.cc ddpg_test.cc DEPS cfgail_rl)
cfgail_test(rl_learning_test LABEL learning TIMEOUT 600 SOURCES learning_test.cc DEPS cfgail_rl)
