cfgail_test(eval_test LABEL unit SOURCES refit_test.cc eval_files_test.cc DEPS cfgail_eval TIMEOUT 600)
