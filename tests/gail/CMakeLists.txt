cfgail_test(gail_test LABEL unit SOURCES losses_test.cc discriminator_test.cc DEPS cfgail_gail)
