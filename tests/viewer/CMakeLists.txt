# Opt-in viewer tests (label "viewer"): ParaView renders and reads what the runs leave, the
# movie is counted. Always built; each test skips itself (ctest: "Not Run", with the reason)
# when pvbatch + xvfb-run, or ffmpeg, are not installed. Run them alone: ctest -L viewer.
add_executable(viewer_test viewer_test.cc)
target_link_libraries(viewer_test PRIVATE ${HDF5_LIBRARIES} PkgConfig::CAIRO GTest::gtest_main)
target_include_directories(viewer_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(viewer_test PRIVATE MUSHY_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                               MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(viewer_test mushy dem_service fem_kinematic)
if(TARGET fem_dealii)
  add_dependencies(viewer_test fem_dealii)
endif()
gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS viewer RESOURCE_LOCK xvfb
                                SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
