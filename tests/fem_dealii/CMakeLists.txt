# Validation of the deal.II capsule FEM against analytic and independent answers. Skipped
# (nothing built) when deal.II is absent.
if(NOT TARGET mushy_fem_dealii)
  message(STATUS "tests/fem_dealii: deal.II not found, skipped")
  return()
endif()
add_executable(fem_dealii_test capsule_validation_test.cc dealii_backend_test.cc)
target_link_libraries(fem_dealii_test PRIVATE mushy_fem_dealii GTest::gtest_main)
gtest_discover_tests(fem_dealii_test DISCOVERY_TIMEOUT 60)
