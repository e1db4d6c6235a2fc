add_subdirectory(engine/shapes)
