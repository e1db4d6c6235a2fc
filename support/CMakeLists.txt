# Placeholder until the case/units library lands; vec2.h is header-only.
add_library(mushy_support INTERFACE)
