add_library(mushy_setup INTERFACE)
