cfgail_test(data_test LABEL unit
  SOURCES minari_dataset_test.cc dataset_errors_test.cc hdf5_validation_test.cc
  DEPS cfgail_data)
