# Translation of a validated case into the services' setup messages and the run's settings.
add_library(mushy_setup STATIC case_setup.cc wire_fields.cc echo_text.cc)
target_link_libraries(mushy_setup PUBLIC mushy_support mushy_proto mushy_enum_names)
