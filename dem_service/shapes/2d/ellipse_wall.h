#pragma once
// Ellipse against walls. Body 1 is the wall, body 2 the grain: the normal points from the wall
// into the grain. The wall normal passed in need not be unit; it is normalised, and a zero or
// non-finite normal throws std::invalid_argument.
#include "dem_service/shapes/2d/contact2d.h"
#include "dem_service/shapes/2d/ellipse.h"

namespace mushy::dem {

// Half-plane wall (a die): the grain side is {x : (x − point_on_line)·inward_normal > 0}.
// Deepest point X = support_point(e, −n); δ = h(−n) − (c − p)·n (negative = gap);
// point = midpoint of X and its projection on the line.
Contact2D contact_line(const Ellipse& e, Vec2 point_on_line, Vec2 inward_normal);

// Segment p0–p1 of a wall polyline with the grain on the inward_normal side (must be
// perpendicular to p1 − p0, else std::invalid_argument). The line contact applies only if the
// deepest point projects inside [p0, p1]; otherwise the record is empty (touching = false,
// overlap = 0) and corners are handled by contact_vertex.
Contact2D contact_segment(const Ellipse& e, Vec2 p0, Vec2 p1, Vec2 inward_normal);

// A polygon corner p against the grain: q = closest boundary point of e to p (Eberly);
// δ = +|q − p| when p is inside e, −|q − p| outside; normal = −(outward normal of e at q);
// point = (p + q)/2.
Contact2D contact_vertex(const Ellipse& e, Vec2 p);

}  // namespace mushy::dem
