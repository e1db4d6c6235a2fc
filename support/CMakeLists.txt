# Shared support code: units, the declared case schema (each module's keys in schema/) and the
# validated Case.
# vec2.h is header-only and needs nothing.
add_library(mushy_support STATIC
  units.cc
  case_schema.cc
  schema/key_builders.cc
  schema/knob_keys.cc
  schema/run_keys.cc
  schema/fem_keys.cc
  schema/dem_keys.cc
  schema/liquid_keys.cc
  schema/output_keys.cc
  schema/coupling_keys.cc
  case.cc
  case_builder.cc
  case_text.cc
  magnet_size.cc)
target_link_libraries(mushy_support PRIVATE PkgConfig::TOMLPP)
# Enumerated keys take their allowed values from the contract's enums (proto/enum_names.h).
target_link_libraries(mushy_support PRIVATE mushy_enum_names)
