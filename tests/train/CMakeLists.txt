cfgail_test(train_test LABEL unit SOURCES config_test.cc resume_test.cc run_start_test.cc refit_test.cc rollout_test.cc methods_test.cc preset_test.cc memory_estimate_test.cc DEPS cfgail_train TIMEOUT 600)
cfgail_test(learning_test LABEL learning SOURCES learning_test.cc point_mass_test.cc DEPS cfgail_train TIMEOUT 900)
# data parallelism on 2 ranks: one binary under mpirun (its own main joins MPI), so not discovered
add_executable(mpi_test mpi_test.cc)
target_link_libraries(mpi_test PRIVATE cfgail_train GTest::gtest)
set_property(TARGET mpi_test PROPERTY JOB_POOL_COMPILE heavy)
add_test(NAME MpiTest.TwoRanksKeepOneState
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:mpi_test>)
set_tests_properties(MpiTest.TwoRanksKeepOneState PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
