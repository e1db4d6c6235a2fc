add_library(mushy_results INTERFACE)
