#include "dem_service/engine/liquid/cells/liquid_cells_2d.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mushy::dem::liquid {
namespace {

int ccw(int i) {
  return (i + 1) % 3;
}
int cw(int i) {
  return (i + 2) % 3;
}

struct FaceInfo {
  int index = -1;  // the face's cell index in the last update; -1 for a new face
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Delaunay::Point;
using VertexHandle = Delaunay::Vertex_handle;
using FaceHandle = Delaunay::Face_handle;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_inputs(std::span<const Vec2> centres, std::span<const double> radii,
                  std::span<const Vec2> velocities, double dt) {
  const std::size_t n = centres.size();
  if (radii.size() != n || velocities.size() != n)
    throw std::invalid_argument(
        "LiquidCells2D::update: centres, radii and velocities must have "
        "one entry per grain (got " +
        std::to_string(n) + ", " + std::to_string(radii.size()) + ", " +
        std::to_string(velocities.size()) + ")");
  if (n < 3)
    throw std::invalid_argument("LiquidCells2D::update: need at least 3 grains, got " +
                                std::to_string(n));
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("LiquidCells2D::update: dt must be finite and > 0, got " +
                                std::to_string(dt));
  for (std::size_t g = 0; g < n; ++g) {
    if (!std::isfinite(centres[g].x) || !std::isfinite(centres[g].y) ||
        !std::isfinite(velocities[g].x) || !std::isfinite(velocities[g].y))
      throw std::invalid_argument("LiquidCells2D::update: grain " + std::to_string(g) +
                                  " has a non-finite centre or velocity");
    if (!(radii[g] > 0.0) || !std::isfinite(radii[g]))
      throw std::invalid_argument("LiquidCells2D::update: grain " + std::to_string(g) +
                                  " has radius " + std::to_string(radii[g]) +
                                  "; radii must be finite and > 0");
  }
}

}  // namespace

struct LiquidCells2D::Impl {
  LiquidParameters p;
  Delaunay dt;
  std::vector<VertexHandle> handle;  // per grain
  CellMesh<Vec2, 3> mesh;
  GrainLoads<Vec2> grain_loads;
  LiquidTotals totals;
  TopologyStats stats;
  CellPressureModel<Vec2, 3> model;
  // Scratch of move_in_place(), kept across updates.
  std::vector<Point> old;                         // per grain: its point before this update
  std::vector<char> back;                         // per grain: sent back to old
  std::vector<int> sent_back;                     // those grains
  std::vector<std::pair<FaceHandle, int>> stack;  // edges to test (Lawson)

  void rebuild(std::span<const Vec2> centres) {
    std::vector<std::pair<Point, int>> points;
    points.reserve(centres.size());
    for (std::size_t g = 0; g < centres.size(); ++g)
      points.emplace_back(Point(centres[g].x, centres[g].y), static_cast<int>(g));
    dt.clear();
    dt.insert(points.begin(), points.end());  // spatially sorted insertion
    if (dt.dimension() < 2)
      throw std::invalid_argument(
          "LiquidCells2D::update: the grain centres are all on one "
          "line; the liquid cells need a 2D triangulation");
    handle.assign(centres.size(), VertexHandle());
    for (auto v : dt.finite_vertex_handles()) handle[v->info()] = v;
    for (std::size_t g = 0; g < centres.size(); ++g)
      if (handle[g] == VertexHandle())
        throw std::invalid_argument("LiquidCells2D::update: grain " + std::to_string(g) +
                                    " has the same centre as another grain");
  }

  // Moves the vertices to their new centres keeping the triangulation, checked by exact
  // predicates (as LiquidCells3D's kVerify): every point is moved, every cell's orientation
  // evaluated; the grains of inverted cells go back to their last centres (repeated until no
  // cell is inverted: at worst all are back, the last valid triangulation). Hull vertices that
  // turned reflex leave the hull by flips of their infinite edges; the Lawson flips of the
  // edges that fail the empty-circle predicate then make it Delaunay again (in 2D they always
  // reach it), and CGAL's Delaunay move takes each grain sent back to its centre. One
  // orientation and one in-circle predicate per cell when nothing changes. nullptr on success,
  // else why it must be rebuilt.
  const char* move_in_place(std::span<const Vec2> centres, std::uint64_t& flips,
                            std::uint64_t& relocated) {
    const std::size_t n = centres.size();
    old.resize(n);
    for (std::size_t g = 0; g < n; ++g) {
      old[g] = handle[g]->point();
      handle[g]->set_point(Point(centres[g].x, centres[g].y));
    }
    back.assign(n, 0);
    sent_back.clear();
    for (bool again = true; again;) {
      again = false;
      for (auto f : dt.finite_face_handles()) {
        if (CGAL::orientation(f->vertex(0)->point(), f->vertex(1)->point(),
                              f->vertex(2)->point()) == CGAL::LEFT_TURN)
          continue;
        bool any = false;
        for (int j = 0; j < 3; ++j) {
          const int g = f->vertex(j)->info();
          if (back[g]) continue;
          back[g] = 1;
          sent_back.push_back(g);
          handle[g]->set_point(old[g]);
          any = true;
        }
        if (!any) return "a cell inverted with its grains at their last centres";
        again = true;
      }
    }
    auto& tds = dt.tds();
    const VertexHandle inf = dt.infinite_vertex();
    // A hull vertex that turned reflex (moved inside the line of its hull neighbours) leaves
    // the hull: flip the infinite edge at it into the finite edge between its neighbours.
    // Each flip removes a hull vertex, so this ends.
    bool changed = true;
    while (changed) {
      changed = false;
      auto fc = dt.incident_faces(inf), done = fc;
      do {
        FaceHandle f = fc;
        const int i = f->index(inf);
        // Hull edge p → q counter-clockwise; g the next infinite face, edge q → r.
        const VertexHandle p = f->vertex(cw(i)), q = f->vertex(ccw(i));
        FaceHandle g = f->neighbor(cw(i));
        const VertexHandle r = g->vertex(ccw(g->index(inf)));
        if (r != p && dt.number_of_vertices() > 3 &&
            CGAL::orientation(p->point(), q->point(), r->point()) == CGAL::RIGHT_TURN &&
            q->degree() > 3) {
          tds.flip(f, cw(i));
          ++flips;
          changed = true;
          break;  // the circulator is stale
        }
      } while (++fc != done);
    }
    bool left = false, right = false;  // the hull must be convex now
    auto hull = dt.incident_vertices(inf), hull_done = hull;
    do {
      auto a = hull, b = hull, c = hull;
      ++b;
      ++c;
      ++c;
      const auto o = CGAL::orientation(a->point(), b->point(), c->point());
      left |= o == CGAL::LEFT_TURN;
      right |= o == CGAL::RIGHT_TURN;
    } while (++hull != hull_done);
    if (left && right) return "the hull stopped being convex";
    // Lawson: every inner edge once, then the outer edges of each flipped quadrilateral.
    stack.clear();
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e)
      if (!locally_delaunay(e->first, e->second)) stack.emplace_back(e->first, e->second);
    const std::uint64_t limit = 10 * n + 100;
    while (!stack.empty()) {
      auto [f, i] = stack.back();
      stack.pop_back();
      if (locally_delaunay(f, i)) continue;  // already repaired, or no longer an edge of f
      const FaceHandle nb = f->neighbor(i);
      dt.flip(f, i);
      if (++flips > limit) return "too many flips";
      // After the flip f and nb share the new edge; their other edges are the quadrilateral's.
      for (const FaceHandle h : {f, nb}) {
        const int k = h->index(h == f ? nb : f);
        stack.emplace_back(h, ccw(k));
        stack.emplace_back(h, cw(k));
      }
    }
    for (const int g : sent_back) {
      const VertexHandle v = dt.move_if_no_collision(handle[g], Point(centres[g].x, centres[g].y));
      if (v != handle[g])
        throw std::invalid_argument("LiquidCells2D::update: grain " + std::to_string(g) +
                                    " has the same centre as grain " + std::to_string(v->info()));
      ++relocated;
    }
    return nullptr;
  }

  // True when edge i of f is a hull edge or its opposite vertex is not strictly inside f's
  // circumcircle (cocircular points are Delaunay either way).
  bool locally_delaunay(FaceHandle f, int i) const {
    const FaceHandle nb = f->neighbor(i);
    if (dt.is_infinite(f) || dt.is_infinite(nb)) return true;
    const Point& q = nb->vertex(nb->index(f))->point();
    return CGAL::side_of_oriented_circle(f->vertex(0)->point(), f->vertex(1)->point(),
                                         f->vertex(2)->point(), q) != CGAL::ON_POSITIVE_SIDE;
  }

  void read_cells() {
    mesh.clear();
    const std::size_t n = dt.number_of_faces();
    mesh.vertices.resize(n);
    mesh.neighbours.resize(n);
    mesh.previous.resize(n);
    int c = 0;
    for (auto f : dt.finite_face_handles()) {
      mesh.previous[c] = f->info().index;
      f->info().index = c++;
    }
    c = 0;
    for (auto f : dt.finite_face_handles()) {
      for (int j = 0; j < 3; ++j) {
        mesh.vertices[c][j] = f->vertex(j)->info();
        const FaceHandle nb = f->neighbor(j);
        mesh.neighbours[c][j] = dt.is_infinite(nb) ? -1 : nb->info().index;
      }
      ++c;
    }
  }

  void shapes(std::span<const Vec2> centres, std::span<const double> radii) {
    const std::size_t n = mesh.size();
    mesh.shape.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const auto& v = mesh.vertices[c];
      mesh.shape[c] = triangle_cell({centres[v[0]], centres[v[1]], centres[v[2]]},
                                    {radii[v[0]], radii[v[1]], radii[v[2]]}, p.min_angle_deg,
                                    p.max_angle_deg, p.thickness);
    }
    double mean_radius = 0.0;
    for (double r : radii) mean_radius += r;
    mean_radius /= static_cast<double>(radii.size());
    CellPressureModel<Vec2, 3>::classify(mesh, p, p.alpha_radius_factor * mean_radius, totals);
  }
};

LiquidCells2D::LiquidCells2D(const LiquidParameters& parameters) : impl_(std::make_unique<Impl>()) {
  parameters.validate();
  impl_->p = parameters;
}
LiquidCells2D::~LiquidCells2D() = default;
LiquidCells2D::LiquidCells2D(LiquidCells2D&&) noexcept = default;
LiquidCells2D& LiquidCells2D::operator=(LiquidCells2D&&) noexcept = default;

void LiquidCells2D::update(std::span<const Vec2> centres, std::span<const double> radii,
                           std::span<const Vec2> velocities, double dt) {
  check_inputs(centres, radii, velocities, dt);
  Impl& m = *impl_;
  TopologyStats& s = m.stats;
  auto t0 = Clock::now();
  s.flips = 0;
  s.relocated = 0;
  s.rebuild_reason = nullptr;
  if (m.handle.empty()) {
    s.rebuild_reason = "first update";
  } else if (m.handle.size() != centres.size()) {
    s.rebuild_reason = "the number of grains changed";
  } else if (m.p.rebuild_every_step) {
    s.rebuild_reason = "rebuild_every_step";
  } else {
    s.rebuild_reason = m.move_in_place(centres, s.flips, s.relocated);
  }
  s.rebuilt = s.rebuild_reason != nullptr;
  if (s.rebuilt) {
    m.rebuild(centres);
    ++s.rebuilds;
  } else {
    s.rebuild_reason = "";
    ++s.moves;
  }
  s.flips_total += s.flips;
  s.relocated_total += s.relocated;
  m.read_cells();
  s.triangulation_seconds = seconds_since(t0);

  t0 = Clock::now();
  m.shapes(centres, radii);
  s.geometry_seconds = seconds_since(t0);

  t0 = Clock::now();
  m.model.advance(m.mesh, centres, radii, velocities, dt, m.p, s.rebuilt, m.totals,
                  &s.reynolds_guard_hits);
  CellPressureModel<Vec2, 3>::loads(m.mesh, radii, velocities, m.p, m.grain_loads,
                                    &s.reynolds_guard_hits);
  s.pressure_seconds = seconds_since(t0);

  ++s.updates;
  s.triangulation_seconds_total += s.triangulation_seconds;
  s.geometry_seconds_total += s.geometry_seconds;
  s.pressure_seconds_total += s.pressure_seconds;
}

const CellMesh<Vec2, 3>& LiquidCells2D::cells() const {
  return impl_->mesh;
}
const GrainLoads<Vec2>& LiquidCells2D::loads() const {
  return impl_->grain_loads;
}
const LiquidTotals& LiquidCells2D::totals() const {
  return impl_->totals;
}
const TopologyStats& LiquidCells2D::stats() const {
  return impl_->stats;
}
const LiquidParameters& LiquidCells2D::parameters() const {
  return impl_->p;
}

void LiquidCells2D::reset() {
  Impl& m = *impl_;
  m.dt.clear();
  m.handle.clear();
  m.mesh.clear();
  m.model.reset();
  m.stats = TopologyStats{};
  m.totals = LiquidTotals{};
}

}  // namespace mushy::dem::liquid
