cfgail_test(scm_test LABEL unit SOURCES vae_test.cc causal_model_test.cc counterfactuals_test.cc DEPS cfgail_scm)
