# Liquid-pressure cells (thesis chapters 5 and 6): Delaunay cells of the grain centres (CGAL,
# kept inside the .cc files), the pressure model, the loads on the grains.
add_library(mushy_liquid_cells STATIC
  cell_geometry.cc
  cell_liquid_velocity.cc
  cell_pressure.cc
  flow_laws.cc
  liquid_cells_2d.cc
  liquid_cells_3d.cc
  liquid_parameters.cc
  pressure_exchange.cc
)
target_link_libraries(mushy_liquid_cells PUBLIC mushy_dem_state_file PRIVATE CGAL::CGAL)
