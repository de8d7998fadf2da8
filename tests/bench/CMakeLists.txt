cfgail_test(bench_test LABEL unit SOURCES update_bench_test.cc DEPS cfgail_bench TIMEOUT 300)
