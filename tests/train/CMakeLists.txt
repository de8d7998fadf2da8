cfgail_test(train_test LABEL unit SOURCES config_test.cc rollout_test.cc methods_test.cc preset_test.cc memory_estimate_test.cc DEPS cfgail_run TIMEOUT 600)
cfgail_test(learning_test LABEL learning SOURCES learning_test.cc point_mass_test.cc DEPS cfgail_run TIMEOUT 900)
