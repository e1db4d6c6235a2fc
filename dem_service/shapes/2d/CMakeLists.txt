# 2D contact geometry: shapes in, contact records out. Needs only the header-only
# support/vec2.h (include paths are rooted at the repository), so it links nothing.
add_library(mushy_shapes STATIC
  ellipse.cc
  ellipse_contact.cc
  ellipse_wall.cc
)
