cfgail_test(expert_test LABEL env SOURCES expert_test.cc DEPS cfgail_expert)
