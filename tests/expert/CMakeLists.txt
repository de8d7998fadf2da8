cfgail_test(expert_test LABEL env SOURCES expert_test.cc DEPS cfgail_expert)
# the env benchmark, linked from bench/ directly (cfgail_bench needs the train module)
cfgail_test(env_bench_test LABEL env
  SOURCES env_bench_test.cc ${PROJECT_SOURCE_DIR}/bench/env_bench.cc DEPS cfgail_expert)
target_include_directories(env_bench_test PRIVATE ${PROJECT_SOURCE_DIR})
