cfgail_test(train_test LABEL unit SOURCES config_test.cc resume_test.cc refit_test.cc rollout_test.cc methods_test.cc DEPS cfgail_train TIMEOUT 600)
cfgail_test(learning_test LABEL learning SOURCES learning_test.cc DEPS cfgail_train TIMEOUT 900)
