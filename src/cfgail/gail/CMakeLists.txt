# module gail: discriminator D(s, g, a), GAIL loss (eq. 7 / eq. 8), gradient penalty, rewards
cfgail_library(cfgail_gail
  SOURCES losses.cc discriminator.cc discriminator_batch.cc
  DEPS cfgail_nn cfgail_core)
