cfgail_test(rl_test LABEL unit SOURCES replay_buffer_test.cc ddpg_test.cc DEPS cfgail_rl)
cfgail_test(rl_learning_test LABEL learning TIMEOUT 600 SOURCES learning_test.cc DEPS cfgail_rl)
cfgail_test(rl_update_bench_test LABEL unit
  SOURCES update_bench_test.cc ${PROJECT_SOURCE_DIR}/bench/update_bench.cc DEPS cfgail_rl)
target_include_directories(rl_update_bench_test PRIVATE ${PROJECT_SOURCE_DIR}/bench)
