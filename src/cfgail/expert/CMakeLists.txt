# module expert: the Policy interface and the scripted experts (no LibTorch)
cfgail_library(cfgail_expert
  SOURCES fetch_obs.cc scripted.cc slide_expert.cc policy.cc
  DEPS cfgail_env)
