# module nn: MLP builder, running Normaliser, parameter copy and polyak helpers, the BLAS core,
# data-parallel gradients and broadcasts
cfgail_library(cfgail_nn
  SOURCES normaliser.cc mlp.cc blas.cc archive.cc tensor_rows.cc data_parallel.cc
  DEPS cfgail_core ${TORCH_LIBRARIES})
