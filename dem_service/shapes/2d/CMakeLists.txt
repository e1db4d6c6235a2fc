# 2D contact geometry: shapes in, contact records out. Needs only the header-only
# support/vec2.h and the dimension-generic headers in shapes/ (pw_newton.h, contact_records.h,
# unit_normal.h; include paths are rooted at the repository), so it links nothing.
add_library(mushy_shapes STATIC
  ellipse.cc
  ellipse_contact.cc
  ellipse_wall.cc
)
