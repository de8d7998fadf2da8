cfgail_test(data_test LABEL unit
  SOURCES minari_dataset_test.cc dataset_errors_test.cc hdf5_validation_test.cc
  DEPS cfgail_data)
# the fuzz harness of damaged datasets: a short run here; scripts/test.sh --sanitize --fuzz-long
# runs it for ten minutes
add_executable(dataset_fuzz dataset_fuzz.cc)
target_link_libraries(dataset_fuzz PRIVATE cfgail_data GTest::gtest)
add_test(NAME DatasetFuzz.DamagedDatasetsNeverCrash
         COMMAND dataset_fuzz --seconds 30 --cli $<TARGET_FILE:cfgail>)
set_tests_properties(DatasetFuzz.DamagedDatasetsNeverCrash PROPERTIES LABELS unit TIMEOUT 90)
