# Results of a run: the HDF5 file (written incrementally), its XDMF sidecar, PNG plots, summary.
# Layout of the file: docs/results_layout.md.
add_library(mushy_results STATIC
  results_writer.cc
  interface_history.cc
  xdmf.cc
  view.cc
  movie.cc
  plots.cc
  study_plots.cc
  sweep_plots.cc
  sweep_surface_plot.cc
  summary.cc
  run_observables.cc
  study_file.cc
  sweep_file.cc
  colormap.cc
  impl/h5.cc
  impl/results_file.cc
  impl/plot_canvas.cc
  impl/table_legend.cc
  impl/snapshot.cc
  impl/fem_mesh.cc
  impl/fem_plot.cc
  impl/coupling_series.cc
  impl/metric_series.cc
  impl/interface_series.cc
  impl/distribution_series.cc
  impl/crop_series.cc
  impl/setup_group.cc
  impl/frame_series.cc
  impl/stored_run.cc
  impl/section.cc
  impl/gif_writer.cc)
target_link_libraries(mushy_results PUBLIC mushy_proto PRIVATE ${HDF5_LIBRARIES} PkgConfig::CAIRO)
target_include_directories(mushy_results SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})

# view.py's body is kept as Python (view_script.py) and compiled in as a string.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/view_script.py MUSHY_VIEW_SCRIPT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/orchestrator/results/view_script_text.h.in
     "// Generated from orchestrator/results/view_script.py.\n#pragma once\n"
     "namespace mushy::results {\ninline constexpr char kViewScriptText[] = R\"mushyview(@MUSHY_VIEW_SCRIPT@)mushyview\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/orchestrator/results/view_script_text.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/orchestrator/results/view_script_text.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS view_script.py)
target_include_directories(mushy_results PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
