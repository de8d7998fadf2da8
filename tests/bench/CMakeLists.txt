# the benchmarks behind `cfgail bench`, run with tiny budgets: JSON shape and sane rates
cfgail_test(bench_test LABEL unit SOURCES update_bench_test.cc env_bench_test.cc DEPS cfgail_bench
            TIMEOUT 300)
