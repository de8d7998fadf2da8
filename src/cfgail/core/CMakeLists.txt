cfgail_library(cfgail_core
  SOURCES rng.cc files.cc progress.cc json.cc sha256.cc run_lock.cc gzip.cc phase_times.cc memory.cc
    config_fields.cc file_format.cc
  DEPS nlohmann_json::nlohmann_json ZLIB::ZLIB)
