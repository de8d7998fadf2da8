# the commit a run was built from goes into its run.json: regenerated at every build, so a
# commit made after configuring is still recorded right
set(build_commit_cc ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
add_custom_target(cfgail_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${build_commit_cc}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${build_commit_cc}
  COMMENT "Recording the source commit")
cfgail_library(cfgail_run
  SOURCES run_directory.cc run_files.cc checkpoint.cc trainer.cc mpi_world.cc ${build_commit_cc}
  DEPS cfgail_train MPI::MPI_C)
add_dependencies(cfgail_run cfgail_build_commit)
