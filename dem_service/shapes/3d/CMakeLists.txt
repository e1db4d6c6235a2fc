# 3D contact geometry (spheres, spheroids, planes, revolved walls): shapes in, Contact3D out.
# Needs only the header-only support/vec3.h, support/quaternion.h and the 2D GeometryOptions
# header, and the dimension-generic headers in shapes/ shared with 2D (include paths are rooted
# at the repository), so it links nothing.
add_library(mushy_shapes3d STATIC
  spheroid.cc
  spheroid_plane.cc
  spheroid_contact.cc
  frustum.cc
)
