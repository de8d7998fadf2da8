# data: Minari-layout demonstration datasets over the HDF5 C API
cfgail_library(cfgail_data
  SOURCES hdf5_io.cc hdf5_validation.cc episode_check.cc episode_hdf5.cc minari_metadata.cc
          minari_writer.cc minari_reader.cc
          dataset_summary.cc
  DEPS cfgail_core hdf5::hdf5)
