# The checkpoint file format (binary sections, checksummed, atomic rename): both engines' state.
add_library(mushy_dem_state_file STATIC engine/core/state_file.cc)

add_subdirectory(engine/shapes)
add_subdirectory(engine/liquid/cells)
# The 3D grains (spheres, spheroids): geometry and the engine, each its own library.
foreach(sub engine/shapes3d engine3d)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The engine: everything but the shapes' geometry (engine/shapes) and the service wrapper.
add_library(mushy_dem_engine STATIC
  engine/contact/law_registry.cc
  engine/core/engine.cc
  engine/core/neighbour_list.cc
  engine/core/time_step.cc
  engine/metrics/alignment.cc
  engine/metrics/crop.cc
  engine/walls/wall_polygon.cc)
target_link_libraries(mushy_dem_engine PUBLIC mushy_shapes mushy_liquid_cells mushy_dem_state_file)

add_subdirectory(service3d)

add_library(mushy_dem_service STATIC dem_service.cc)
target_link_libraries(mushy_dem_service PUBLIC mushy_dem_engine mushy_dem_service3d mushy_wire
                                               mushy_proto)

add_executable(dem_service main.cc)
target_link_libraries(dem_service PRIVATE mushy_dem_service)
