# End-to-end and service-harness tests: real service processes speaking the real contract.
add_executable(e2e_test orchestrator_test.cc service_harness_test.cc coupling_test.cc
                        axisymmetric_test.cc pressure_time_step_test.cc quasi_static_test.cc
                        billet_resume_test.cc crop_test.cc)
target_link_libraries(e2e_test PRIVATE mushy_wire ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(e2e_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(e2e_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                            MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(e2e_test mushy dem_service fem_kinematic)
if(TARGET fem_dealii)
  # The default case (EndToEnd.DefaultCaseRunsShortened) runs the deal.II capsule.
  add_dependencies(e2e_test fem_dealii)
endif()
gtest_discover_tests(e2e_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# `mushy study` (issue 14) and `mushy sweep` (issue 16) end to end: real runs through the pool.
add_executable(study_e2e_test study_test.cc sweep_test.cc)
target_link_libraries(study_e2e_test PRIVATE ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(study_e2e_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(study_e2e_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                  MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(study_e2e_test mushy dem_service fem_kinematic)
if(TARGET fem_dealii)
  # Sweep.Optimise* runs the deal.II capsule (its crop loss varies with the die angle).
  add_dependencies(study_e2e_test fem_dealii)
endif()
gtest_discover_tests(study_e2e_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Stability at the extremes (issue 14): the small capsule at each extreme, bounded, refused or
# stopped with a named error (docs/accuracy.md). Its deal.II rows need fem_dealii.
add_executable(extremes_test extremes_test.cc)
target_link_libraries(extremes_test PRIVATE ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(extremes_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(extremes_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                 MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(extremes_test mushy dem_service fem_kinematic)
if(TARGET fem_dealii)
  add_dependencies(extremes_test fem_dealii)
endif()
gtest_discover_tests(extremes_test TEST_FILTER "-ExtremesLong.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)
# The dense packing that used to push grains out of the cavity needs 300 grains (about 80 s).
gtest_discover_tests(extremes_test TEST_FILTER "ExtremesLong.*" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 900 LABELS long)

# Every key a service takes, echoed by that service (SetupReply.parameters) with its value.
add_executable(keys_echo_test keys_echo_test.cc)
target_link_libraries(keys_echo_test PRIVATE mushy_orchestrator GTest::gtest_main)
target_compile_definitions(keys_echo_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                  MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(keys_echo_test dem_service fem_kinematic)
if(TARGET fem_dealii)
  add_dependencies(keys_echo_test fem_dealii)
endif()
gtest_discover_tests(keys_echo_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The wire fuzzer (issue 17): 10^4 messages per service here; MUSHY_FUZZ_MESSAGES=100000 for the
# long campaign (see the file's header).
add_executable(wire_fuzz_test wire_fuzz_test.cc)
target_link_libraries(wire_fuzz_test PRIVATE mushy_orchestrator GTest::gtest_main)
target_compile_definitions(wire_fuzz_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                  MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wire_fuzz_test dem_service fem_kinematic)
gtest_discover_tests(wire_fuzz_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The kill campaign (issue 17): label "long" (not under the sanitizers); MUSHY_KILL_TRIALS for more.
add_executable(kill_campaign_test kill_campaign_test.cc)
target_link_libraries(kill_campaign_test PRIVATE ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(kill_campaign_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(kill_campaign_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                      MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(kill_campaign_test mushy dem_service fem_kinematic)
gtest_discover_tests(kill_campaign_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS long)

# `mushy sweep` under `mpirun -n 2` (issue 16): the pool's data through two ranks, a worker
# rank's failed run recorded, rank 0's error ending every rank (docs/cluster.md).
find_package(MPI REQUIRED COMPONENTS C)
add_executable(mpi_sweep_test mpi_sweep_test.cc)
target_link_libraries(mpi_sweep_test PRIVATE ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(mpi_sweep_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(mpi_sweep_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                  MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  MUSHY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(mpi_sweep_test mushy dem_service fem_kinematic)
gtest_discover_tests(mpi_sweep_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
