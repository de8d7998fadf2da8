cfgail_test(core_test LABEL unit
  SOURCES rng_test.cc files_test.cc sha256_test.cc run_lock_test.cc gzip_test.cc phase_times_test.cc
    config_fields_test.cc file_format_test.cc
  DEPS cfgail_core)
