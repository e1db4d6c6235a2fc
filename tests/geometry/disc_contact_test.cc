// Disc contacts against hand values.
#include "dem_service/shapes/2d/disc_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace mushy::dem {
namespace {

void expect_vec(Vec2 a, Vec2 b, double tol = 1e-14) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

TEST(DiscContact, DiscDisc) {
  // 3-4-5 triangle: distance 5, radii 2 and 3.5 -> overlap 0.5.
  const Contact2D c = contact_disc_disc({{1.0, 1.0}, 2.0}, {{4.0, 5.0}, 3.5});
  EXPECT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, 0.5, 1e-14);
  expect_vec(c.normal, {0.6, 0.8});
  // Surface points (1,1)+2n = (2.2, 2.6) and (4,5)-3.5n = (1.9, 2.2); midpoint below.
  expect_vec(c.point, {2.05, 2.4});
  const Contact2D apart = contact_disc_disc({{0.0, 0.0}, 1.0}, {{3.0, 0.0}, 1.0});
  EXPECT_FALSE(apart.touching);
  EXPECT_NEAR(apart.overlap, -1.0, 1e-14);
}

TEST(DiscContact, Line) {
  // Floor y = 0 with the grain above; disc of radius 1 at height 0.75.
  const Contact2D c = contact_disc_line({{2.0, 0.75}, 1.0}, {-7.0, 0.0}, {0.0, 3.0});
  EXPECT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, 0.25, 1e-14);
  expect_vec(c.normal, {0.0, 1.0});
  expect_vec(c.point, {2.0, -0.125});
  EXPECT_THROW(contact_disc_line({{0, 0}, 1.0}, {0, 0}, {0, 0}), std::invalid_argument);
  try {  // the message: the routine and two components (the check is shared with 3D)
    contact_disc_line({{0, 0}, 1.0}, {0, 0}, {0, 0});
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "contact_disc_line: inward_normal must be a finite non-zero vector (got (0, 0))");
  }
}

TEST(DiscContact, Segment) {
  const Vec2 p0{0.0, 0.0}, p1{1.0, 0.0}, n{0.0, 1.0};
  const Contact2D inside = contact_disc_segment({{0.5, 0.5}, 0.6}, p0, p1, n);
  EXPECT_TRUE(inside.touching);
  EXPECT_NEAR(inside.overlap, 0.1, 1e-14);
  // Centre beyond p1: no segment contact (the corner takes it).
  const Contact2D outside = contact_disc_segment({{1.2, 0.5}, 0.6}, p0, p1, n);
  EXPECT_FALSE(outside.touching);
  EXPECT_EQ(outside.overlap, 0.0);
  EXPECT_THROW(contact_disc_segment({{0, 0}, 1.0}, p0, p1, {1.0, 1.0}), std::invalid_argument);
}

TEST(DiscContact, Vertex) {
  const Contact2D c = contact_disc_vertex({{0.0, 0.0}, 1.0}, {0.3, 0.4});
  EXPECT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, 0.5, 1e-14);
  expect_vec(c.normal, {-0.6, -0.8});  // from the corner into the grain
  expect_vec(c.point, {0.5 * (0.3 + 0.6), 0.5 * (0.4 + 0.8)});
}

}  // namespace
}  // namespace mushy::dem
