#The coupling schemes' pressure updates (no services, no I/O: unit-tested on fixed points).
add_library(
    mushy_coupling STATIC pressure_update.cc constant_relaxation.cc aitken_relaxation.cc iqn_ils.cc
                   pressure_residual.cc)
    target_link_libraries(mushy_coupling PUBLIC mushy_setup)
