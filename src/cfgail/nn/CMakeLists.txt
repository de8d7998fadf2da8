# module nn: MLP builder, running Normaliser, parameter copy and polyak helpers, the BLAS core
cfgail_library(cfgail_nn
  SOURCES normaliser.cc mlp.cc blas.cc archive.cc tensor_rows.cc
  DEPS cfgail_core ${TORCH_LIBRARIES})
