# Results of a run: the HDF5 file (written incrementally), its XDMF sidecar, PNG plots, summary.
# Layout of the file: docs/results_layout.md.
add_library(mushy_results STATIC
  results_writer.cc
  interface_history.cc
  xdmf.cc
  plots.cc
  summary.cc
  colormap.cc
  impl/h5.cc
  impl/results_file.cc
  impl/plot_canvas.cc
  impl/snapshot.cc
  impl/fem_mesh.cc
  impl/fem_plot.cc
  impl/coupling_series.cc
  impl/stored_run.cc
  impl/section.cc)
target_link_libraries(mushy_results PUBLIC mushy_proto PRIVATE ${HDF5_LIBRARIES} PkgConfig::CAIRO)
target_include_directories(mushy_results SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
