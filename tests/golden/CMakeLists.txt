# Golden regression (tests/golden/golden_test.cc): the shipped cases' results data bit for bit.
# Label golden: the Release build only (the goldens are its bits; the sanitizer pass builds at
# another optimisation level).
add_executable(golden_test golden_test.cc)
target_link_libraries(golden_test PRIVATE ${HDF5_LIBRARIES} GTest::gtest_main)
target_include_directories(golden_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(golden_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                               MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(golden_test mushy dem_service fem_kinematic)
if(TARGET fem_dealii)
  add_dependencies(golden_test fem_dealii)
endif()
gtest_discover_tests(golden_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS golden)
