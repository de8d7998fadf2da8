cfgail_library(cfgail_eval
  SOURCES eval_files.cc saved_policy.cc run_analysis.cc
  DEPS cfgail_run)
