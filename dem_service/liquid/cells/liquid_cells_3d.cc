#include "dem_service/liquid/cells/liquid_cells_3d.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem_service/liquid/cells/compact_layout.h"
#include "dem_service/liquid/cells/delaunay_margins_3d.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/liquid/cells/liquid_cells_base.h"

namespace mushy::dem::liquid {
namespace {

struct VertexInfo {
  int grain = -1;  // -1: a vertex CGAL just made (a relocation)
};
struct CellInfo {
  int index = -1;  // the cell's index in the last read-out; -1 for a new cell
};

// Time-stamped vertices and cells: CGAL then orders and hashes handles by their creation
// (its maps and sets in a vertex's removal, its flips) instead of by their addresses, so the
// tetrahedralisation's changes do not depend on the heap, and a checkpoint (which cannot
// give the elements their old addresses) restores them exactly, time stamps included.
template <class Base>
struct Stamped : Base {
  using Has_timestamp = CGAL::Tag_true;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = Stamped<typename Base::template Rebind_TDS<Tds2>::Other>;
  };
  using Base::Base;
  std::size_t time_stamp() const { return stamp; }
  void set_time_stamp(const std::size_t& ts) { stamp = ts; }
  std::size_t stamp = std::size_t(-1);
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = Stamped<CGAL::Triangulation_vertex_base_with_info_3<VertexInfo, Kernel>>;
using Cb = Stamped<CGAL::Triangulation_cell_base_with_info_3<
    CellInfo, Kernel, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Delaunay::Point;
using VertexHandle = Delaunay::Vertex_handle;
using CellHandle = Delaunay::Cell_handle;

constexpr double kInf = std::numeric_limits<double>::infinity();
// kVerify's bounding points: their grain index, and their distance from the grains' box centre
// over the box's half-size.
constexpr int kBounding = -2;
constexpr double kBoundingFactor = 1000.0;

// The time-stamp counter of a Compact_container is private; a checkpoint must read and set it
// (the next element made takes it). The explicit instantiation below names the member, which
// the language allows for a private one.
using VertexContainer = Tds::Vertex_range;
using CellContainer = Tds::Cell_range;
struct VertexCounter {
  using type = std::atomic<std::size_t> VertexContainer::*;
  friend type counter_member(VertexCounter);
};
struct CellCounter {
  using type = std::atomic<std::size_t> CellContainer::*;
  friend type counter_member(CellCounter);
};
template <class Tag, typename Tag::type Member>
struct ExposeCounter {
  friend typename Tag::type counter_member(Tag) { return Member; }
};
template struct ExposeCounter<VertexCounter, &VertexContainer::time_stamp>;
template struct ExposeCounter<CellCounter, &CellContainer::time_stamp>;

std::atomic<std::size_t>& stamp_counter(VertexContainer& cc) {
  return cc.*counter_member(VertexCounter());
}
std::atomic<std::size_t>& stamp_counter(CellContainer& cc) {
  return cc.*counter_member(CellCounter());
}

Vec3 vec(const Point& p) {
  return {p.x(), p.y(), p.z()};
}
Point point(Vec3 v) {
  return {v.x, v.y, v.z};
}

}  // namespace

void LiquidCells3DOptions::validate() const {
  if (!(min_dihedral_deg >= 0.0 && min_dihedral_deg < 70.0))
    throw std::invalid_argument(
        "LiquidCells3DOptions: min_dihedral_deg must be in [0, 70) (0: off), got " +
        std::to_string(min_dihedral_deg));
  if (!(max_dihedral_deg > 71.0 && max_dihedral_deg <= 180.0))
    throw std::invalid_argument(
        "LiquidCells3DOptions: max_dihedral_deg must be in (71, 180] (180: off), got " +
        std::to_string(max_dihedral_deg));
  if (!(rebuild_fraction >= 0.0 && rebuild_fraction <= 1.0))
    throw std::invalid_argument("LiquidCells3DOptions: rebuild_fraction must be in [0, 1], got " +
                                std::to_string(rebuild_fraction));
  if (!(check_fraction >= 0.0 && check_fraction <= 1.0))
    throw std::invalid_argument("LiquidCells3DOptions: check_fraction must be in [0, 1], got " +
                                std::to_string(check_fraction));
}

struct LiquidCells3D::Impl : LiquidCellsBase<LiquidCells3D::Impl, Vec3, 4> {
  static constexpr const char* kWho = "LiquidCells3D::update";
  LiquidCells3DOptions o;
  Delaunay dt;
  std::vector<VertexHandle> handle;  // per grain
  std::vector<Vec3> reference;       // per grain: where its margin is measured from
  std::vector<double> margin;        // per grain (m)
  MotionStats3D motion;
  std::vector<int> past;                            // scratch: grains past their margin
  std::vector<char> bad;                            // scratch (kVerify): grain marked
  std::vector<int> marked;                          // scratch (kVerify)
  std::vector<std::array<VertexHandle, 5>> facets;  // scratch (kVerify): failed facets
  std::uint64_t flips = 0;                          // this update's flips (kVerify)
  bool bounded = false;                             // the 8 bounding points are in dt
  Vec3 box_centre{};
  double box_half = 0.0;
  std::vector<Vec3> xyz_centres, xyz_velocities;  // buffers of update_xyz()
  std::vector<CellHandle> cell_scratch;

  int grain(VertexHandle v) const { return v->info().grain; }

  // Which of the two finite cells of an inner facet takes it when each facet is visited once:
  // the cell (c, opposite vertex j) whose own vertex comes before the other cell's by grain,
  // then by position (the bounding points share a grain index). Not by the cells' addresses:
  // those follow the heap's layout, and the order of the facets found moves the results by
  // rounding between runs of the same case.
  bool takes_facet(CellHandle c, int j) const {
    const VertexHandle u = c->vertex(j), e = dt.mirror_vertex(c, j);
    if (grain(u) != grain(e)) return grain(u) < grain(e);
    const CGAL::Comparison_result r = CGAL::compare_xyz(u->point(), e->point());
    return r == CGAL::EQUAL ? &*c < &*c->neighbor(j) : r == CGAL::SMALLER;
  }

  void begin_update() {
    flips = 0;
    motion.past_margin = motion.relocated = motion.new_cells = 0;
    motion.verify_passes = motion.failed_predicates = 0;
  }

  const char* keep_triangulation(std::span<const Vec3> centres) {
    if (outside_box(centres)) return "a grain left the bounding points' box";
    return move(centres);
  }

  void end_topology() {
    stats.relocated = motion.relocated;
    stats.flips = flips;
    motion.past_margin_total += motion.past_margin;
    motion.relocated_total += motion.relocated;
    motion.min_margin = o.topology == TopologyUpdate3D::kVerify ? 0.0 : smallest_margin();
  }

  // The cells are read again unless the tetrahedralisation is the same as at the last update.
  void read_cells_out(bool rebuilt) {
    const bool changed = rebuilt || motion.relocated > 0 || flips > 0;
    if (changed || mesh.size() != count_grain_cells()) {
      read_cells();
    } else {
      for (std::size_t c = 0; c < mesh.size(); ++c) mesh.previous[c] = static_cast<int>(c);
    }
  }

  void note_loads_seconds(double seconds) { motion.loads_seconds = seconds; }

  void build_triangulation(std::span<const Vec3> centres) {
    std::vector<std::pair<Point, VertexInfo>> points;
    points.reserve(centres.size());
    for (std::size_t g = 0; g < centres.size(); ++g)
      points.emplace_back(point(centres[g]), VertexInfo{static_cast<int>(g)});
    // kVerify: 8 bounding points far outside (grain kBounding) make the hull theirs, so a
    // change of the grains' hull is an inner flip, not a broken convexity; their cells are not
    // liquid cells (neighbour −1, as the infinite ones). They change only cells whose
    // circumradius is ~kBoundingFactor × the grains' extent: hull slivers, degenerate anyway.
    bounded = o.topology == TopologyUpdate3D::kVerify;
    if (bounded && !spans_3d(centres))
      throw std::invalid_argument(
          "LiquidCells3D::update: the grain centres are all on one plane; the liquid cells "
          "need a 3D tetrahedralisation");
    if (bounded) {
      Vec3 lo = centres[0], hi = centres[0];
      for (const Vec3& x : centres) {
        lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
        hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
      }
      box_centre = (lo + hi) * 0.5;
      box_half = 0.5 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
      const double d = kBoundingFactor * box_half;
      for (int k = 0; k < 8; ++k)
        points.emplace_back(
            point(box_centre + Vec3{k & 1 ? d : -d, k & 2 ? d : -d, k & 4 ? d : -d}),
            VertexInfo{kBounding});
    }
    dt.clear();
    dt.insert(points.begin(), points.end());  // spatially sorted insertion
    if (dt.dimension() < 3)
      throw std::invalid_argument(
          "LiquidCells3D::update: the grain centres are all on one plane; the liquid cells "
          "need a 3D tetrahedralisation");
    index_grains(dt, centres.size());
    reference.assign(centres.begin(), centres.end());
    margin.assign(centres.size(), kInf);
    if (margins_on())
      for (auto c : dt.all_cell_handles()) margins_of_cell(c, false);
  }

  // Not all on one plane (exactly): the bounding points would hide that from dt.dimension().
  static bool spans_3d(std::span<const Vec3> centres) {
    const Kernel k;
    const Point a = point(centres[0]);
    std::size_t i = 1;
    while (i < centres.size() && point(centres[i]) == a) ++i;
    if (i == centres.size()) return false;
    const Point b = point(centres[i]);
    while (i < centres.size() && k.collinear_3_object()(a, b, point(centres[i]))) ++i;
    if (i == centres.size()) return false;
    const Point c = point(centres[i]);
    for (; i < centres.size(); ++i)
      if (k.orientation_3_object()(a, b, c, point(centres[i])) != CGAL::COPLANAR) return true;
    return false;
  }

  bool margins_on() const { return o.topology == TopologyUpdate3D::kMargins && o.use_margins; }

  // Lowers the margins of the grains in one check computed now (check margin m at the current
  // points): the grain's budget relative to its reference is m minus the largest offset of the
  // check's grains from their references (so every grain within its budget is within m of
  // where it is now).
  template <std::size_t K>
  void lower(const std::array<int, K>& grains, double m) {
    double offset = 0.0;
    if (margins_on())
      for (int g : grains) offset = std::max(offset, norm(vec(handle[g]->point()) - reference[g]));
    const double budget = std::max(0.0, m - offset);
    for (int g : grains) margin[g] = std::min(margin[g], budget);
  }

  // The checks of cell c: its orientation and the empty-sphere test with each finite neighbour
  // (finite c); hull convexity at its three hull edges (infinite c). both_sides false: each pair
  // of finite cells once (a global pass).
  void margins_of_cell(CellHandle c, bool both_sides) {
    if (!dt.is_infinite(c)) {
      std::array<Vec3, 4> x;
      std::array<int, 4> g;
      for (int i = 0; i < 4; ++i) {
        x[i] = vec(c->vertex(i)->point());
        g[i] = grain(c->vertex(i));
      }
      lower(g, orientation_margin(x[0], x[1], x[2], x[3]));
      for (int j = 0; j < 4; ++j) {
        const CellHandle n = c->neighbor(j);
        if (dt.is_infinite(n)) continue;
        if (!both_sides && !takes_facet(c, j)) continue;
        const VertexHandle e = dt.mirror_vertex(c, j);
        lower(std::array<int, 5>{g[0], g[1], g[2], g[3], grain(e)},
              sphere_margin({x[0], x[1], x[2], x[3], vec(e->point())}));
      }
      return;
    }
    const int inf = c->index(dt.infinite_vertex());
    for (int j = 0; j < 4; ++j) {
      if (j == inf) continue;
      const VertexHandle d = dt.mirror_vertex(c, j);  // across the hull edge opposite j
      std::array<int, 4> g{};
      std::array<Vec3, 4> x;
      int m = 0;
      for (int i = 0; i < 4; ++i) {
        if (i == inf) continue;
        x[m] = vec(c->vertex(i)->point());
        g[m++] = grain(c->vertex(i));
      }
      x[3] = vec(d->point());
      g[3] = grain(d);
      lower(g, orientation_margin(x[0], x[1], x[2], x[3]));
    }
  }

  // Exact test (CGAL's predicates) of every check involving v: its cells positively oriented,
  // their facets locally Delaunay, the hull convex where v is on it.
  bool star_is_delaunay(VertexHandle v) {
    cell_scratch.clear();
    dt.incident_cells(v, std::back_inserter(cell_scratch));
    const auto& gt = dt.geom_traits();
    const auto orientation = gt.orientation_3_object();
    const auto in_sphere = gt.side_of_oriented_sphere_3_object();
    for (CellHandle c : cell_scratch) {
      if (!dt.is_infinite(c)) {
        const Point &a = c->vertex(0)->point(), &b = c->vertex(1)->point(),
                    &q = c->vertex(2)->point(), &d = c->vertex(3)->point();
        if (orientation(a, b, q, d) != CGAL::POSITIVE) return false;
        for (int j = 0; j < 4; ++j) {
          const CellHandle n = c->neighbor(j);
          if (dt.is_infinite(n)) continue;
          if (in_sphere(a, b, q, d, dt.mirror_vertex(c, j)->point()) == CGAL::ON_POSITIVE_SIDE)
            return false;
        }
        continue;
      }
      const int inf = c->index(dt.infinite_vertex());
      // The finite cell behind the hull facet gives the inside's side of the facet's plane.
      const Point inside = dt.mirror_vertex(c, inf)->point();
      std::array<Point, 4> x;
      for (int i = 0; i < 4; ++i) x[i] = i == inf ? inside : c->vertex(i)->point();
      const CGAL::Orientation inner = orientation(x[0], x[1], x[2], x[3]);
      if (inner == CGAL::COPLANAR) return false;
      for (int j = 0; j < 4; ++j) {
        if (j == inf) continue;
        x[inf] = dt.mirror_vertex(c, j)->point();
        const CGAL::Orientation s = orientation(x[0], x[1], x[2], x[3]);
        if (s != inner && s != CGAL::COPLANAR) return false;  // reflex hull edge
      }
    }
    return true;
  }

  // Every predicate of the tetrahedralisation at the vertices' current points, exactly; the
  // grains of the failed ones are marked in `bad` (newly marked ones appended to `marked`).
  // Returns the number of failed predicates.
  // Every predicate of the tetrahedralisation at the vertices' current points, exactly. The
  // failed empty-sphere predicates go to `facets` as {facet a, b, c; apex p of the cell; mirror
  // q}; the grains of failed orientation and hull predicates (no flip repairs those) are marked
  // in `bad` and appended to `marked`. Returns the number of failed predicates.
  std::uint64_t verify_all(std::vector<char>& bad, std::vector<int>& marked,
                           std::vector<std::array<VertexHandle, 5>>& facets,
                           std::uint64_t& topological) {
    facets.clear();
    topological = 0;
    const auto& gt = dt.geom_traits();
    const auto orientation = gt.orientation_3_object();
    const auto in_sphere = gt.side_of_oriented_sphere_3_object();
    std::uint64_t failed = 0;
    auto mark = [&](VertexHandle v) {
      const int g = grain(v);
      if (g >= 0 && !bad[g]) {  // the bounding points stay put
        bad[g] = 1;
        marked.push_back(g);
      }
    };
    for (auto c : dt.all_cell_handles()) {
      if (!dt.is_infinite(c)) {
        const Point &a = c->vertex(0)->point(), &b = c->vertex(1)->point(),
                    &q = c->vertex(2)->point(), &d = c->vertex(3)->point();
        if (orientation(a, b, q, d) != CGAL::POSITIVE) {
          ++failed;
          ++topological;
          for (int i = 0; i < 4; ++i) mark(c->vertex(i));
          continue;
        }
        for (int j = 0; j < 4; ++j) {
          const CellHandle n = c->neighbor(j);
          if (dt.is_infinite(n) || !takes_facet(c, j)) continue;  // each inner facet once
          const VertexHandle e = dt.mirror_vertex(c, j);
          if (in_sphere(a, b, q, d, e->point()) == CGAL::ON_POSITIVE_SIDE) {
            ++failed;
            facets.push_back({c->vertex((j + 1) & 3), c->vertex((j + 2) & 3),
                              c->vertex((j + 3) & 3), c->vertex(j), e});
          }
        }
        continue;
      }
      if (bounded) continue;  // the hull is the bounding points': it never changes
      // Hull convexity at the three hull edges of this infinite cell (as star_is_delaunay).
      const int inf = c->index(dt.infinite_vertex());
      const VertexHandle behind = dt.mirror_vertex(c, inf);
      std::array<Point, 4> x;
      for (int i = 0; i < 4; ++i) x[i] = i == inf ? behind->point() : c->vertex(i)->point();
      const CGAL::Orientation inner = orientation(x[0], x[1], x[2], x[3]);
      bool ok = inner != CGAL::COPLANAR;
      for (int j = 0; ok && j < 4; ++j) {
        if (j == inf) continue;
        x[inf] = dt.mirror_vertex(c, j)->point();
        const CGAL::Orientation s = orientation(x[0], x[1], x[2], x[3]);
        ok = s == inner || s == CGAL::COPLANAR;
      }
      if (!ok) {
        ++failed;
        ++topological;
        for (int i = 0; i < 4; ++i)
          if (i != inf) mark(c->vertex(i));
        mark(behind);
        for (int j = 0; j < 4; ++j)
          if (j != inf) mark(dt.mirror_vertex(c, j));
      }
    }
    return failed;
  }

  // Lawson's repair of one failed empty-sphere predicate, if its facet is still there and still
  // fails: the 2-3 flip of the facet when the union of its two cells is convex there, else the
  // 3-2 flip of one of its edges of degree 3 (CGAL refuses a flip whose cells would not be
  // positively oriented). False: not flippable now (perhaps after other flips).
  bool flip_facet(const std::array<VertexHandle, 5>& f) {
    CellHandle c;
    int i[4];
    if (!dt.is_cell(f[3], f[0], f[1], f[2], c, i[0], i[1], i[2], i[3])) return false;
    const int j = i[0];  // the apex: the facet is opposite it
    const CellHandle n = c->neighbor(j);
    if (dt.is_infinite(n) || dt.mirror_vertex(c, j) != f[4]) return false;
    const auto in_sphere = dt.geom_traits().side_of_oriented_sphere_3_object();
    if (in_sphere(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                  c->vertex(3)->point(), f[4]->point()) != CGAL::ON_POSITIVE_SIDE)
      return false;  // already repaired by another flip
    if (dt.flip(c, j)) return true;
    for (int a = 1; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        if (dt.flip(c, i[a], i[b])) return true;
    return false;
  }

  // kVerify: all points to their new centres and every predicate checked, pass after pass
  // until all hold: the grains of failed orientation / hull predicates go back to their last
  // certified centres; failed empty-sphere predicates are flipped (Lawson), or, where no flip
  // is possible, their grains go back too. The tetrahedralisation is then the Delaunay one of
  // the points as they are, and CGAL's Delaunay move takes each grain sent back to its centre.
  const char* move_verified(std::span<const Vec3> centres) {
    const std::size_t n = centres.size();
    for (std::size_t g = 0; g < n; ++g) handle[g]->set_point(point(centres[g]));
    bad.assign(n, 0);
    past.clear();
    motion.verify_passes = 0;
    motion.failed_predicates = 0;
    const double limit = o.rebuild_fraction * static_cast<double>(n);
    for (int pass = 0;; ++pass) {
      if (pass == 64) return "the predicates kept failing";
      marked.clear();
      std::uint64_t topological = 0;
      const std::uint64_t failed = verify_all(bad, marked, facets, topological);
      ++motion.verify_passes;
      motion.failed_predicates += failed;
      if (failed == 0) break;
      if (topological == 0) {
        std::uint64_t made = 0;
        if (o.flip_repair)
          for (const auto& f : facets) made += flip_facet(f) ? 1 : 0;
        flips += made;
        if (made > 0) continue;
        for (const auto& f : facets)  // stuck: their grains go back
          for (VertexHandle v : f) {
            const int g = grain(v);
            if (g >= 0 && !bad[g]) {
              bad[g] = 1;
              marked.push_back(g);
            }
          }
      }
      if (marked.empty()) return "a predicate fails with its grains at certified centres";
      for (int g : marked) {
        handle[g]->set_point(point(reference[g]));
        past.push_back(g);
      }
      if (past.size() > limit) return "too many grains changed their cells";
    }
    motion.past_margin = past.size();
    std::vector<CellHandle> made;
    for (int g : past)
      if (const char* why = relocate(g, centres[g], made)) return why;
    reference.assign(centres.begin(), centres.end());  // certified: Delaunay at these centres
    return nullptr;
  }

  // Moves every grain: in place within the margins, else checked exactly, else relocated.
  // nullptr on success, else why it must be rebuilt.
  const char* move(std::span<const Vec3> centres) {
    if (o.topology == TopologyUpdate3D::kVerify) return move_verified(centres);
    const std::size_t n = centres.size();
    past.clear();
    for (std::size_t g = 0; g < n; ++g) {
      if (o.use_margins && norm2(centres[g] - reference[g]) < margin[g] * margin[g]) {
        handle[g]->set_point(point(centres[g]));
      } else {
        past.push_back(static_cast<int>(g));
      }
    }
    motion.past_margin = past.size();
    if (o.use_margins && past.size() > o.check_fraction * static_cast<double>(n))
      return "too many grains past their margins";
    // The grains within their margins are moved: the triangulation is still Delaunay with the
    // others at their old points. Now the others, one at a time.
    std::vector<int> to_relocate;
    for (int g : past) {
      const VertexHandle v = handle[g];
      const Point old = v->point();
      v->set_point(point(centres[g]));
      if (star_is_delaunay(v)) {
        recertify(v);
      } else {
        v->set_point(old);
        to_relocate.push_back(g);
      }
    }
    if (to_relocate.size() > o.rebuild_fraction * static_cast<double>(n))
      return "too many grains changed their cells";
    std::vector<CellHandle> made;
    for (int g : to_relocate) {
      if (const char* why = relocate(g, centres[g], made)) return why;
      reference[g] = centres[g];
      margin[g] = kInf;
      if (margins_on())
        for (CellHandle c : made) margins_of_cell(c, true);
    }
    return nullptr;
  }

  // Grain g to its new centre by CGAL's Delaunay move, the cells it made in `made`; nullptr, or
  // why the triangulation must be rebuilt. Throws when g lands on another grain's centre.
  const char* relocate(int g, const Vec3& centre, std::vector<CellHandle>& made) {
    made.clear();
    const VertexHandle v = dt.move_if_no_collision_and_give_new_cells(handle[g], point(centre),
                                                                      std::back_inserter(made));
    if (grain(v) != -1 && grain(v) != g) throw_same_centre(g, grain(v));
    v->info().grain = g;
    handle[g] = v;
    if (dt.dimension() < 3) return "the triangulation lost a dimension";
    ++motion.relocated;
    motion.new_cells += made.size();
    return nullptr;
  }

  // v passed the exact test at its new point: it is its own reference again, with the margins
  // of all checks involving it (those of its cells and their facets, the hull at it).
  void recertify(VertexHandle v) {
    const int g = grain(v);
    reference[g] = vec(v->point());
    margin[g] = kInf;
    if (!margins_on()) return;
    for (CellHandle c : cell_scratch) margins_of_cell(c, true);
  }

  // A liquid cell: finite, and no bounding point among its vertices.
  bool is_grain_cell(CellHandle h) const {
    if (dt.is_infinite(h)) return false;
    if (!bounded) return true;
    for (int j = 0; j < 4; ++j)
      if (grain(h->vertex(j)) < 0) return false;
    return true;
  }

  std::size_t count_grain_cells() const {
    if (!bounded) return dt.number_of_finite_cells();
    std::size_t n = 0;
    for (auto h : dt.finite_cell_handles()) n += is_grain_cell(h) ? 1 : 0;
    return n;
  }

  // True when a grain has gone so far that the bounding points no longer bound it well.
  bool outside_box(std::span<const Vec3> centres) const {
    if (!bounded) return false;
    const double limit = 0.5 * kBoundingFactor * box_half;
    for (const Vec3& x : centres) {
      const Vec3 d = x - box_centre;
      if (std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > limit) return true;
    }
    return false;
  }

  void read_cells() {
    mesh.clear();
    int c = 0;
    for (auto h : dt.finite_cell_handles()) {
      if (!is_grain_cell(h)) {
        h->info().index = -1;
        continue;
      }
      mesh.previous.push_back(h->info().index);
      h->info().index = c++;
    }
    const std::size_t n = static_cast<std::size_t>(c);
    mesh.vertices.resize(n);
    mesh.neighbours.resize(n);
    c = 0;
    for (auto h : dt.finite_cell_handles()) {
      if (h->info().index < 0) continue;
      for (int j = 0; j < 4; ++j) {
        mesh.vertices[c][j] = grain(h->vertex(j));
        const CellHandle nb = h->neighbor(j);
        mesh.neighbours[c][j] = dt.is_infinite(nb) ? -1 : nb->info().index;
      }
      ++c;
    }
  }

  void cell_shapes(std::span<const Vec3> centres, std::span<const double> radii) {
    const std::size_t n = mesh.size();
    mesh.shape.resize(n);
    const bool dihedral = o.min_dihedral_deg > 0.0 || o.max_dihedral_deg < 180.0;
    const double lo = o.min_dihedral_deg * std::numbers::pi / 180.0;
    const double hi = o.max_dihedral_deg * std::numbers::pi / 180.0;
    for (std::size_t c = 0; c < n; ++c) {
      const auto& v = mesh.vertices[c];
      const std::array<Vec3, 4> x{centres[v[0]], centres[v[1]], centres[v[2]], centres[v[3]]};
      auto& s = mesh.shape[c];
      s = tetrahedron_cell(x, {radii[v[0]], radii[v[1]], radii[v[2]], radii[v[3]]},
                           p.height_ratio_min, p.height_ratio_max);
      if (dihedral && !s.degenerate) {
        const auto a = tetrahedron_dihedral_angles(x);
        s.degenerate = *std::min_element(a.begin(), a.end()) < lo ||
                       *std::max_element(a.begin(), a.end()) > hi;
      }
    }
    double mean_radius = 0.0;
    for (double r : radii) mean_radius += r;
    mean_radius /= static_cast<double>(radii.size());
    CellPressureModel<Vec3, 4>::classify(mesh, p, p.alpha_radius_factor * mean_radius, totals);
  }

  // The checkpoint, as LiquidCells2D's: the tetrahedralisation slot by slot with CGAL's free
  // lists (compact_layout.h), then what the next move() reads (references, margins, the bounding
  // box) and the counters.
  void write_state(StateWriter& w) const {
    const auto& tds = dt.tds();
    const CompactLayout vl = CompactLayout::of(tds.vertices()), cl = CompactLayout::of(tds.cells());
    vl.write(w);
    cl.write(w);
    std::vector<double> xyz(3 * vl.capacity);
    std::vector<int> vinfo(2 * vl.capacity, -1), cv(4 * cl.capacity, -1), cn(4 * cl.capacity, -1),
        cindex(cl.capacity, -1);
    for (auto v = tds.vertices().begin(); v != tds.vertices().end(); ++v) {
      const int i = vl.slot(&*v);
      xyz[3 * i] = v->point().x();
      xyz[3 * i + 1] = v->point().y();
      xyz[3 * i + 2] = v->point().z();
      vinfo[2 * i] = v->info().grain;
      vinfo[2 * i + 1] = v->cell() == CellHandle() ? -1 : cl.slot(&*v->cell());
    }
    for (auto c = tds.cells().begin(); c != tds.cells().end(); ++c) {
      const int i = cl.slot(&*c);
      for (int j = 0; j < 4; ++j) {
        if (c->vertex(j) != VertexHandle()) cv[4 * i + j] = vl.slot(&*c->vertex(j));
        if (c->neighbor(j) != CellHandle()) cn[4 * i + j] = cl.slot(&*c->neighbor(j));
      }
      cindex[i] = c->info().index;
    }
    w.put_doubles(xyz);
    w.put_ints(vinfo);
    w.put_ints(cv);
    w.put_ints(cn);
    w.put_ints(cindex);
    std::vector<double> stamps(vl.capacity + cl.capacity, -1.0);  // exact below 2^53
    for (auto v = tds.vertices().begin(); v != tds.vertices().end(); ++v)
      stamps[vl.slot(&*v)] = static_cast<double>(v->time_stamp());
    for (auto c = tds.cells().begin(); c != tds.cells().end(); ++c)
      stamps[vl.capacity + cl.slot(&*c)] = static_cast<double>(c->time_stamp());
    w.put_doubles(stamps);
    w.put_u64(stamp_counter(const_cast<Tds&>(tds).vertices()).load());
    w.put_u64(stamp_counter(const_cast<Tds&>(tds).cells()).load());
    w.put_u64(static_cast<std::uint64_t>(tds.dimension() + 2));
    w.put_u64(vl.slot(&*dt.infinite_vertex()));
    std::vector<int> handles;
    for (const VertexHandle h : handle) handles.push_back(vl.slot(&*h));
    w.put_ints(handles);
    std::vector<double> ref;
    for (const Vec3& x : reference) ref.insert(ref.end(), {x.x, x.y, x.z});
    w.put_doubles(ref);
    w.put_doubles(margin);
    for (const std::uint64_t k :
         {motion.past_margin, motion.relocated, motion.new_cells, motion.verify_passes,
          motion.failed_predicates, motion.past_margin_total, motion.relocated_total, flips})
      w.put_u64(k);
    w.put_f64(motion.min_margin);
    w.put_f64(motion.loads_seconds);
    w.put_bool(bounded);
    w.put_doubles({box_centre.x, box_centre.y, box_centre.z, box_half});
    write_common(w);
  }

  // Into a fresh Impl (the caller swaps it in when this returns).
  void read_state(StateReader& r) {
    auto& tds = dt.tds();
    const CompactLayout vl = CompactLayout::read(r, "cells.vertex_slots"),
                        cl = CompactLayout::read(r, "cells.cell_slots");
    const std::vector<double> xyz = r.get_doubles("cells.vertex_points", 3 * vl.capacity);
    const std::vector<int> vinfo = r.get_ints("cells.vertex_info", 2 * vl.capacity),
                           cv = r.get_ints("cells.cell_vertices", 4 * cl.capacity),
                           cn = r.get_ints("cells.cell_neighbours", 4 * cl.capacity),
                           cindex = r.get_ints("cells.cell_index", cl.capacity);
    const std::vector<double> stamps =
        r.get_doubles("cells.time_stamps", vl.capacity + cl.capacity);
    const std::uint64_t vertex_counter = r.get_u64("cells.vertex_stamp_counter"),
                        cell_counter = r.get_u64("cells.cell_stamp_counter");
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      const bool used = i < vl.capacity ? !vl.is_free(static_cast<int>(i))
                                        : !cl.is_free(static_cast<int>(i - vl.capacity));
      const double limit = static_cast<double>(i < vl.capacity ? vertex_counter : cell_counter);
      if (used && !(stamps[i] >= 0.0 && stamps[i] < limit))
        r.fail("cells.time_stamps: a stamp outside [0, its counter)");
    }
    const std::uint64_t dimension_code = r.get_u64("cells.dimension");
    if (dimension_code > 5) r.fail("cells.dimension: not a dimension of a triangulation");
    const int dimension = static_cast<int>(dimension_code) - 2;
    const std::size_t infinite = r.get_u64("cells.infinite_vertex");
    vl.check_references(r, vinfo, 2, 1, 1, cl, "cells.vertex_info");
    cl.check_references(r, cv, 4, 0, 4, vl, "cells.cell_vertices");
    cl.check_references(r, cn, 4, 0, 4, cl, "cells.cell_neighbours");
    if (infinite >= vl.capacity || vl.is_free(static_cast<int>(infinite)))
      r.fail("cells.infinite_vertex: a slot that holds no vertex");
    const std::vector<int> handles = r.get_ints("cells.grain_vertices");
    for (const int k : handles)
      if (k < 0) r.fail("cells.grain_vertices: a slot that holds no vertex");
    for (const int k : handles)
      if (!vl.holds(k)) r.fail("cells.grain_vertices: a slot that holds no element");
    const std::vector<double> ref = r.get_doubles("cells.references", 3 * handles.size());
    std::vector<double> margins = r.get_doubles("cells.margins", handles.size());
    MotionStats3D m;
    std::uint64_t flip_count = 0;
    for (std::uint64_t* k :
         {&m.past_margin, &m.relocated, &m.new_cells, &m.verify_passes, &m.failed_predicates,
          &m.past_margin_total, &m.relocated_total, &flip_count})
      *k = r.get_u64("cells.motion");
    m.min_margin = r.get_f64("cells.motion");
    m.loads_seconds = r.get_f64("cells.motion");
    const bool is_bounded = r.get_bool("cells.bounded");
    const std::vector<double> box = r.get_doubles("cells.box", 4);

    const auto vat = vl.rebuild(tds.vertices());
    const auto cat = cl.rebuild(tds.cells());
    const auto vh = [&](int slot) { return slot < 0 ? VertexHandle() : vat[slot]; };
    const auto ch = [&](int slot) { return slot < 0 ? CellHandle() : cat[slot]; };
    for (std::size_t i = 0; i < vl.capacity; ++i) {
      if (vl.is_free(static_cast<int>(i))) continue;
      vat[i]->set_point(Point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
      vat[i]->info() = VertexInfo{vinfo[2 * i]};
      vat[i]->set_cell(ch(vinfo[2 * i + 1]));
    }
    for (std::size_t i = 0; i < cl.capacity; ++i) {
      if (cl.is_free(static_cast<int>(i))) continue;
      for (int j = 0; j < 4; ++j) {
        cat[i]->set_vertex(j, vh(cv[4 * i + j]));
        cat[i]->set_neighbor(j, ch(cn[4 * i + j]));
      }
      cat[i]->info().index = cindex[i];
    }
    for (std::size_t i = 0; i < vl.capacity; ++i)
      if (!vl.is_free(static_cast<int>(i)))
        vat[i]->set_time_stamp(static_cast<std::size_t>(stamps[i]));
    for (std::size_t i = 0; i < cl.capacity; ++i)
      if (!cl.is_free(static_cast<int>(i)))
        cat[i]->set_time_stamp(static_cast<std::size_t>(stamps[vl.capacity + i]));
    stamp_counter(tds.vertices()) = vertex_counter;
    stamp_counter(tds.cells()) = cell_counter;
    tds.set_dimension(dimension);
    dt.set_infinite_vertex(vat[infinite]);
    handle.clear();
    for (const int k : handles) handle.push_back(vat[k]);
    reference.resize(handles.size());
    for (std::size_t g = 0; g < handles.size(); ++g)
      reference[g] = {ref[3 * g], ref[3 * g + 1], ref[3 * g + 2]};
    margin = std::move(margins);
    motion = m;
    flips = flip_count;
    bounded = is_bounded;
    box_centre = {box[0], box[1], box[2]};
    box_half = box[3];
    read_common(r);
  }

  double smallest_margin() const {
    double m = kInf;
    for (double x : margin) m = std::min(m, x);
    return m;
  }
};

LiquidCells3D::LiquidCells3D(const LiquidParameters& parameters,
                             const LiquidCells3DOptions& options)
    : impl_(std::make_unique<Impl>()) {
  parameters.validate();
  options.validate();
  impl_->p = parameters;
  impl_->o = options;
}
LiquidCells3D::~LiquidCells3D() = default;
LiquidCells3D::LiquidCells3D(LiquidCells3D&&) noexcept = default;
LiquidCells3D& LiquidCells3D::operator=(LiquidCells3D&&) noexcept = default;

void LiquidCells3D::update(std::span<const Vec3> centres, std::span<const double> radii,
                           std::span<const Vec3> velocities, double dt) {
  Impl::check_inputs(centres, radii, velocities, dt);
  impl_->update(centres, radii, velocities, dt);
}

void LiquidCells3D::update_xyz(std::span<const double> centres_xyz, std::span<const double> radii,
                               std::span<const double> velocities_xyz, double dt) {
  if (centres_xyz.size() != 3 * radii.size() || velocities_xyz.size() != 3 * radii.size())
    throw std::invalid_argument(
        "LiquidCells3D::update_xyz: centres and velocities must hold 3 values per radius (got " +
        std::to_string(centres_xyz.size()) + ", " + std::to_string(velocities_xyz.size()) +
        " for " + std::to_string(radii.size()) + " radii)");
  Impl& m = *impl_;
  m.xyz_centres.resize(radii.size());
  m.xyz_velocities.resize(radii.size());
  for (std::size_t g = 0; g < radii.size(); ++g) {
    m.xyz_centres[g] = {centres_xyz[3 * g], centres_xyz[3 * g + 1], centres_xyz[3 * g + 2]};
    m.xyz_velocities[g] = {velocities_xyz[3 * g], velocities_xyz[3 * g + 1],
                           velocities_xyz[3 * g + 2]};
  }
  update(m.xyz_centres, radii, m.xyz_velocities, dt);
}

const CellMesh<Vec3, 4>& LiquidCells3D::cells() const {
  return impl_->mesh;
}
const GrainLoads<Vec3>& LiquidCells3D::loads() const {
  return impl_->grain_loads;
}
const LiquidTotals& LiquidCells3D::totals() const {
  return impl_->totals;
}
const TopologyStats& LiquidCells3D::stats() const {
  return impl_->stats;
}
const MotionStats3D& LiquidCells3D::motion_stats() const {
  return impl_->motion;
}
const LiquidParameters& LiquidCells3D::parameters() const {
  return impl_->p;
}
const LiquidCells3DOptions& LiquidCells3D::options() const {
  return impl_->o;
}

double LiquidCells3D::liquid_fraction() const {
  const auto& t = impl_->totals;
  return t.billet_volume > 0.0 ? t.liquid_volume / t.billet_volume : 0.0;
}

LiquidFrame3D LiquidCells3D::frame(bool active_only) const {
  const auto& mesh = impl_->mesh;
  LiquidFrame3D f;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (active_only && !is_active(mesh.status[c])) continue;
    for (int v : mesh.vertices[c]) f.vertices.push_back(static_cast<std::uint32_t>(v));
    f.pressure.push_back(mesh.pressure[c]);
    f.solid_fraction.push_back(mesh.solid_fraction[c]);
    f.volume.push_back(mesh.shape[c].size);
    f.status.push_back(static_cast<std::uint32_t>(mesh.status[c]));
  }
  return f;
}

void LiquidCells3D::write_state(StateWriter& w) const {
  impl_->write_state(w);
}

void LiquidCells3D::read_state(StateReader& r) {
  auto fresh = std::make_unique<Impl>();
  fresh->p = impl_->p;
  fresh->o = impl_->o;
  fresh->read_state(r);
  impl_ = std::move(fresh);
}

void LiquidCells3D::reset() {
  Impl& m = *impl_;
  m.dt.clear();
  m.handle.clear();
  m.reference.clear();
  m.margin.clear();
  m.motion = MotionStats3D{};
  m.reset_state();
}

void viscous_moments_3d(const LiquidParameters& p, std::span<const double> radii,
                        std::span<const Vec3> omegas, std::vector<Vec3>& out) {
  if (radii.size() != omegas.size())
    throw std::invalid_argument(
        "viscous_moments_3d: radii and omegas must have one entry per grain (got " +
        std::to_string(radii.size()) + " and " + std::to_string(omegas.size()) + ")");
  out.resize(radii.size());
  for (std::size_t g = 0; g < radii.size(); ++g)
    out[g] = viscous_moment_3d(p, radii[g], omegas[g]);  // [6.6]
}

}  // namespace mushy::dem::liquid
