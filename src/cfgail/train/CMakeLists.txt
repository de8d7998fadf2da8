cfgail_library(cfgail_train
  SOURCES config.cc presets.cc rollout.cc policy_learner.cc reward_model.cc counterfactual_model.cc
          her.cc goalgail.cc cf_goalgail.cc methods.cc agent.cc probes.cc run_state.cc algorithm.cc
          data_parallel.cc memory_estimate.cc
  DEPS cfgail_env cfgail_expert cfgail_data cfgail_rl cfgail_gail cfgail_scm)
