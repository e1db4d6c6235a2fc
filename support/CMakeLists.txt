# Shared support code: units, the declared case schema and the validated Case.
# vec2.h is header-only and needs nothing.
add_library(mushy_support STATIC
  units.cc
  case_schema.cc
  case.cc)
target_link_libraries(mushy_support PRIVATE PkgConfig::TOMLPP)
