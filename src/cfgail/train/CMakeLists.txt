# the commit a run was built from goes into its run.json: regenerated at every build, so a
# commit made after configuring is still recorded right
set(build_commit_cc ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
add_custom_target(cfgail_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${build_commit_cc}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${build_commit_cc}
  COMMENT "Recording the source commit")
cfgail_library(cfgail_train
  SOURCES config.cc presets.cc rollout.cc policy_learner.cc reward_model.cc counterfactual_model.cc
          her.cc goalgail.cc cf_goalgail.cc methods.cc agent.cc probes.cc algorithm.cc checkpoint.cc
          run_files.cc trainer.cc run_analysis.cc data_parallel.cc mpi_world.cc memory_estimate.cc saved_policy.cc
          ${build_commit_cc}
  DEPS cfgail_env cfgail_expert cfgail_data cfgail_rl cfgail_gail cfgail_scm MPI::MPI_C)
add_dependencies(cfgail_train cfgail_build_commit)
