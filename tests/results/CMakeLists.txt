# Results file, XDMF sidecar, plots and summary of a synthetic run.
add_executable(results_test
  synthetic_run.cc
  synthetic_run_3d.cc
  fem_mesh_writer_test.cc
  results_writer_test.cc
  xdmf_test.cc
  plots_test.cc
  study_plots_test.cc
  sweep_plots_test.cc
  sweep_surface_plot_test.cc
  summary_test.cc
  resume_test.cc
  frame3d_test.cc
  movie_test.cc
  ${PROJECT_SOURCE_DIR}/orchestrator/results/lsan_suppressions.cc)
target_link_libraries(results_test PRIVATE mushy_results ${HDF5_LIBRARIES} PkgConfig::CAIRO
  GTest::gtest_main)
target_include_directories(results_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
gtest_discover_tests(results_test)
