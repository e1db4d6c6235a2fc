# Validation of the deal.II capsule FEM against analytic and independent answers. Skipped
# (nothing built) when deal.II is absent.
if(NOT TARGET mushy_fem_dealii)
  message(STATUS "tests/fem_dealii: deal.II not found, skipped")
  return()
endif()
add_executable(fem_dealii_test capsule_validation_test.cc dealii_backend_test.cc remesh_test.cc
               segment_pressure_test.cc)
target_link_libraries(fem_dealii_test PRIVATE mushy_fem_dealii GTest::gtest_main)
gtest_discover_tests(fem_dealii_test DISCOVERY_TIMEOUT 60)

# The thesis's working conditions (xi, zeta) from a case to the solver's initial mesh.
add_executable(capsule_conditions_test capsule_conditions_test.cc)
target_link_libraries(capsule_conditions_test PRIVATE mushy_fem_dealii mushy_setup GTest::gtest_main)
gtest_discover_tests(capsule_conditions_test DISCOVERY_TIMEOUT 60)

# The shipped case through the orchestrator (real processes), shortened.
add_executable(fem_dealii_case_test dealii_case_test.cc)
target_link_libraries(fem_dealii_case_test PRIVATE GTest::gtest_main ${HDF5_LIBRARIES})
target_include_directories(fem_dealii_case_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fem_dealii_case_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                        MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fem_dealii_case_test mushy dem_service fem_dealii)
gtest_discover_tests(fem_dealii_case_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Two-way coupling with the deal.II capsule (orchestrator and real services).
add_executable(fem_dealii_coupling_test dealii_coupling_test.cc)
target_link_libraries(fem_dealii_coupling_test PRIVATE GTest::gtest_main ${HDF5_LIBRARIES})
target_include_directories(fem_dealii_coupling_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fem_dealii_coupling_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                                            MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fem_dealii_coupling_test mushy dem_service fem_dealii)
gtest_discover_tests(fem_dealii_coupling_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
