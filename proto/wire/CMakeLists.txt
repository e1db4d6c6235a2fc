# Placeholder until the wire layer lands.
add_library(mushy_wire INTERFACE)
target_link_libraries(mushy_wire INTERFACE mushy_proto)
