# module rl: episode ReplayBuffer with the HER 'future' sampler, and DDPG
cfgail_library(cfgail_rl
  SOURCES replay_buffer.cc ddpg.cc
  DEPS cfgail_nn)
