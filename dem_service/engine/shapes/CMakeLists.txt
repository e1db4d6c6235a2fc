# Placeholder until the ellipse geometry lands.
add_library(mushy_shapes INTERFACE)
