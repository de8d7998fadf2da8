# the commit a run was built from goes into its run.json
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE cfgail_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT cfgail_commit)
  set(cfgail_commit unknown)
endif()
cfgail_library(cfgail_train
  SOURCES config.cc rollout.cc agent.cc run_files.cc trainer.cc
  DEPS cfgail_env cfgail_expert cfgail_data cfgail_rl cfgail_gail cfgail_scm)
set_source_files_properties(trainer.cc PROPERTIES COMPILE_DEFINITIONS CFGAIL_GIT_COMMIT="${cfgail_commit}")
