cfgail_test(run_test LABEL unit SOURCES resume_test.cc run_start_test.cc DEPS cfgail_eval TIMEOUT 600)
# data parallelism on 2 ranks: one binary under mpirun (its own main joins MPI), so not discovered
add_executable(mpi_test mpi_test.cc)
target_link_libraries(mpi_test PRIVATE cfgail_run GTest::gtest)
set_property(TARGET mpi_test PROPERTY JOB_POOL_COMPILE heavy)
add_test(NAME MpiTest.TwoRanksKeepOneState
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:mpi_test>)
set_tests_properties(MpiTest.TwoRanksKeepOneState PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
