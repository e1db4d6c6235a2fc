add_executable(coupling_update_test pressure_update_test.cc pressure_residual_test.cc)
target_link_libraries(coupling_update_test PRIVATE mushy_coupling GTest::gtest_main)
gtest_discover_tests(coupling_update_test)

add_executable(coupling_scheme_test coupling_scheme_test.cc)
target_link_libraries(coupling_scheme_test PRIVATE mushy_orchestrator GTest::gtest_main)
gtest_discover_tests(coupling_scheme_test)

add_executable(quasi_static_watch_test quasi_static_watch_test.cc)
target_link_libraries(quasi_static_watch_test PRIVATE mushy_orchestrator GTest::gtest_main)
gtest_discover_tests(quasi_static_watch_test)

# The numbers of `mushy study` (its end-to-end runs are in tests/e2e/study_test.cc).
add_executable(study_test study_test.cc)
target_link_libraries(study_test PRIVATE mushy_batch GTest::gtest_main)
target_compile_definitions(study_test PRIVATE MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(study_test)

add_executable(sweep_test sweep_test.cc surface_optimiser_test.cc)
target_link_libraries(sweep_test PRIVATE mushy_batch GTest::gtest_main)
target_compile_definitions(sweep_test PRIVATE MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sweep_test)
