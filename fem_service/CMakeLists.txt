# The service shell shared by every FEM backend executable.
add_library(mushy_fem_service STATIC fem_service.cc)
target_link_libraries(mushy_fem_service PUBLIC mushy_wire mushy_support)

add_library(mushy_fem_kinematic STATIC backends/kinematic/kinematic_backend.cc)
target_link_libraries(mushy_fem_kinematic PUBLIC mushy_fem_service)
add_executable(fem_kinematic backends/kinematic/main.cc)
target_link_libraries(fem_kinematic PRIVATE mushy_fem_kinematic)

if(deal.II_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/backends/dealii/CMakeLists.txt)
  add_subdirectory(backends/dealii)
endif()
