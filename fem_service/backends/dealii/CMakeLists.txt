# The deal.II capsule FEM backend (fem_dealii). Only capsule_solver.cc and capsule_assembly.cc
# see deal.II headers (through capsule_solver_impl.h); the rest (cavity constraint, die contact,
# initial mesh, remeshing step, remesher, field transfer) compiles against plain C++ so the heavy
# headers are parsed twice only.
# Debian's deal.II target carries no include directories; /usr/include is dropped from its
# list because -isystem /usr/include breaks libstdc++'s #include_next.
# deal.IIConfig.cmake names its imported targets file without including it.
if(NOT TARGET deal.ii)
  include(${DEAL_II_TARGET_CONFIG})
endif()
set(MUSHY_DEALII_INCLUDES ${DEAL_II_INCLUDE_DIRS})
list(REMOVE_ITEM MUSHY_DEALII_INCLUDES /usr/include)

add_library(mushy_fem_dealii_solver STATIC capsule_solver.cc capsule_assembly.cc
            cavity_constraint.cc die_contact.cc field_transfer.cc initial_mesh.cc parameters.cc
            remesh_step.cc remesher.cc)
target_include_directories(mushy_fem_dealii_solver SYSTEM PRIVATE ${MUSHY_DEALII_INCLUDES})
target_compile_definitions(mushy_fem_dealii_solver PRIVATE ${DEAL_II_USER_DEFINITIONS}
                           $<$<CONFIG:Debug>:${DEAL_II_USER_DEFINITIONS_DEBUG}>)
target_link_libraries(mushy_fem_dealii_solver PUBLIC mushy_support PRIVATE ${DEAL_II_TARGET})

add_library(mushy_fem_dealii STATIC dealii_backend.cc)
target_link_libraries(mushy_fem_dealii PUBLIC mushy_fem_service mushy_fem_dealii_solver
                                             mushy_enum_names)

add_executable(fem_dealii main.cc)
target_link_libraries(fem_dealii PRIVATE mushy_fem_dealii)

# The benchmark (by hand: cmake --build <dir> --target fem_dealii_bench).
add_executable(fem_dealii_bench EXCLUDE_FROM_ALL bench/fem_bench.cc)
target_link_libraries(fem_dealii_bench PRIVATE mushy_fem_dealii_solver)
