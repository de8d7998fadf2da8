# module scm: the structural causal model as two VAEs (eq. 4-6), mu_u* (section 4.3)
cfgail_library(cfgail_scm
  SOURCES vae.cc causal_model.cc counterfactuals.cc
  DEPS cfgail_nn cfgail_core)
