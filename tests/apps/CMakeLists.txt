cfgail_test(cli_test LABEL unit SOURCES cli_test.cc DEPS cfgail_train TIMEOUT 600)
target_compile_definitions(cli_test PRIVATE CFGAIL_BINARY="$<TARGET_FILE:cfgail>")
add_dependencies(cli_test cfgail)
add_test(NAME SweepTest.RunsSkipsAndShares
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh ${CFGAIL_PYTHON} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:cfgail>)
set_tests_properties(SweepTest.RunsSkipsAndShares PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME FiguresTest.TableAndCurvesFromRunDirs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.sh ${CFGAIL_PYTHON} ${PROJECT_SOURCE_DIR})
set_tests_properties(FiguresTest.TableAndCurvesFromRunDirs PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME BadInputsTest.OneClearLineAndNothingTouched
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs_test.py
                 $<TARGET_FILE:cfgail>)
set_tests_properties(BadInputsTest.OneClearLineAndNothingTouched PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME KillResumeTest.KilledRunsContinueExactly
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume_test.py $<TARGET_FILE:cfgail>)
set_tests_properties(KillResumeTest.KilledRunsContinueExactly PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME MpiTrainTest.TwoRanksLearnResumeAndSurviveAKill
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_train_test.py
                 ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:cfgail>)
set_tests_properties(MpiTrainTest.TwoRanksLearnResumeAndSurviveAKill PROPERTIES LABELS learning
                     TIMEOUT 900
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
add_test(NAME SuccessTableTest.SeedsSideBySideAtSharedSteps
         COMMAND ${CFGAIL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/success_table_test.py ${CFGAIL_PYTHON}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(SuccessTableTest.SeedsSideBySideAtSharedSteps PROPERTIES LABELS unit TIMEOUT 60)
