# module nn: MLP builder, running Normaliser, parameter copy and polyak helpers
cfgail_library(cfgail_nn
  SOURCES normaliser.cc mlp.cc
  DEPS cfgail_core ${TORCH_LIBRARIES})
