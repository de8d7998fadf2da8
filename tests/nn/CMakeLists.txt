cfgail_test(nn_test LABEL unit SOURCES normaliser_test.cc mlp_test.cc DEPS cfgail_nn)
