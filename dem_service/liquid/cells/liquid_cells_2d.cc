#include "dem_service/liquid/cells/liquid_cells_2d.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dem_service/liquid/cells/compact_layout.h"
#include "dem_service/liquid/cells/liquid_cells_base.h"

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
struct VertexInfo {
  int grain = -1;
  int slot = -1;  // the vertex's position in CGAL's storage order (Impl::vertex_at)
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Delaunay::Point;
using VertexHandle = Delaunay::Vertex_handle;
using FaceHandle = Delaunay::Face_handle;

}  // namespace

struct LiquidCells2D::Impl : LiquidCellsBase<LiquidCells2D::Impl, Vec2, 3> {
  static constexpr const char* kWho = "LiquidCells2D::update";
  Delaunay dt;
  std::vector<VertexHandle> handle;  // per grain
  // Scratch of move_in_place(), kept across updates.
  std::vector<Point> old;                         // per grain: its point before this update
  std::vector<char> back;                         // per grain: sent back to old
  std::vector<int> sent_back;                     // those grains
  std::vector<std::pair<FaceHandle, int>> stack;  // edges to test (Lawson)

  // The triangulation again as flat arrays in CGAL's storage order, so that the check of
  // every cell streams through memory: at 10⁵ grains CGAL's faces are ~11 MB, and following
  // their neighbour and vertex pointers missed the cache on most edges. Written by
  // read_cells(); kept up to date by read_changed() from the vertices whose stars changed.
  struct Row {
    std::array<int, 3> v;       // slots of the cell's vertices, in CGAL's order
    std::array<int, 3> across;  // slot of the vertex across facet j if that cell has a higher
                                // index (so each inner edge is tested once), else -1
  };
  bool flat = false;                         // the arrays below describe dt
  std::vector<VertexHandle> vertex_at;       // per slot (CGAL's vertex storage order)
  std::vector<int> grain_at;                 // per slot
  std::vector<Point> point_at;               // per slot: the new centre
  std::vector<FaceHandle> face_at;           // per cell
  std::vector<Row> rows;                     // per cell
  std::vector<std::pair<int, int>> failing;  // (cell, facet): fails the in-circle test
  std::vector<int> queue;                    // slots sent back, their cells to check
  std::vector<VertexHandle> changed;         // every face whose row changed has one of these
  bool renumber = false;                     // faces were made or deleted: number them again

  bool read_all_cells = true;  // keep_triangulation() found the flat arrays invalid

  void begin_update() { read_all_cells = true; }

  const char* keep_triangulation(std::span<const Vec2> centres) {
    return move_in_place(centres, stats.flips, stats.relocated, &read_all_cells);
  }

  void read_cells_out(bool rebuilt) {
    if (read_all_cells || rebuilt)
      read_cells();
    else
      read_changed();
  }

  void build_triangulation(std::span<const Vec2> centres) {
    flat = false;
    std::vector<std::pair<Point, VertexInfo>> points;
    points.reserve(centres.size());
    for (std::size_t g = 0; g < centres.size(); ++g)
      points.emplace_back(Point(centres[g].x, centres[g].y), VertexInfo{static_cast<int>(g), -1});
    dt.clear();
    dt.insert(points.begin(), points.end());  // spatially sorted insertion
    if (dt.dimension() < 2)
      throw std::invalid_argument(
          "LiquidCells2D::update: the grain centres are all on one "
          "line; the liquid cells need a 2D triangulation");
    index_grains(dt, centres.size());
  }

  // Moves the vertices to their new centres keeping the triangulation, checked by exact
  // predicates (as LiquidCells3D's kVerify): every point is moved, every cell's orientation
  // evaluated; the grains of inverted cells go back to their last centres (repeated until no
  // cell is inverted: at worst all are back, the last valid triangulation). Hull vertices that
  // turned reflex leave the hull by flips of their infinite edges; the Lawson flips of the
  // edges that fail the empty-circle predicate then make it Delaunay again (in 2D they always
  // reach it), and relocate() takes each grain sent back to its centre. With the
  // flat arrays valid, the orientations and the in-circle tests run on them before CGAL is
  // touched, Lawson starts from the failing edges only, and *read_all comes back false
  // (read_changed() then updates the cells); else they run on CGAL's structure. nullptr on
  // success, else why it must be rebuilt.
  const char* move_in_place(std::span<const Vec2> centres, std::uint64_t& flips,
                            std::uint64_t& relocated, bool* read_all) {
    *read_all = !flat;
    flat = false;  // until the cells are read again (also if an exception leaves dt changed)
    changed.clear();
    renumber = false;
    const std::size_t n = centres.size();
    back.assign(n, 0);
    sent_back.clear();
    stack.clear();
    if (*read_all) {
      old.resize(n);
      for (std::size_t g = 0; g < n; ++g) {
        old[g] = handle[g]->point();
        handle[g]->set_point(Point(centres[g].x, centres[g].y));
      }
      if (const char* why = send_back_general()) return why;
    } else {
      point_at.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& x = centres[grain_at[k]];
        point_at[k] = Point(x.x, x.y);
      }
      if (const char* why = send_back_flat()) return why;
      for (std::size_t k = 0; k < n; ++k) vertex_at[k]->set_point(point_at[k]);
    }
    flips += flip_reflex_hull_vertices(!*read_all);
    if (!hull_convex()) return "the hull stopped being convex";
    if (*read_all) {
      for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e)
        if (!locally_delaunay(e->first, e->second)) stack.emplace_back(e->first, e->second);
    } else {
      for (const auto& [c, j] : failing) stack.emplace_back(face_at[c], j);
      for (const int g : sent_back) {
        auto fc = dt.incident_faces(handle[g]), done = fc;
        do
          for (int j = 0; j < 3; ++j) stack.emplace_back(fc, j);
        while (++fc != done);
      }
    }
    if (const char* why = lawson(n, flips, !*read_all)) return why;
    for (const int g : sent_back) {
      if (!*read_all) {  // its old and new stars change
        renumber = true;
        add_neighbours(handle[g]);
      }
      relocate(g, Point(centres[g].x, centres[g].y));
      if (!*read_all) {
        changed.push_back(handle[g]);
        add_neighbours(handle[g]);
      }
      ++relocated;
    }
    return nullptr;
  }

  void add_neighbours(VertexHandle u) {
    auto vc = dt.incident_vertices(u), done = vc;
    do
      if (!dt.is_infinite(vc)) changed.push_back(vc);
    while (++vc != done);
  }

  // CGAL's points moved already; old[g]: the last ones.
  const char* send_back_general() {
    for (bool again = true; again;) {
      again = false;
      for (auto f : dt.finite_face_handles()) {
        if (CGAL::orientation(f->vertex(0)->point(), f->vertex(1)->point(),
                              f->vertex(2)->point()) == CGAL::LEFT_TURN)
          continue;
        bool any = false;
        for (int j = 0; j < 3; ++j) {
          const int g = f->vertex(j)->info().grain;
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
    return nullptr;
  }

  // The same on the flat arrays (point_at: the new centres; CGAL still holds the last ones),
  // and the inner edges failing the in-circle test once no cell is inverted.
  const char* send_back_flat() {
    failing.clear();
    queue.clear();
    for (std::size_t c = 0; c < rows.size(); ++c) {
      const Row& r = rows[c];
      const Point &a = point_at[r.v[0]], &b = point_at[r.v[1]], &d = point_at[r.v[2]];
      if (CGAL::orientation(a, b, d) != CGAL::LEFT_TURN) {
        if (!send_back(r)) return "a cell inverted with its grains at their last centres";
        continue;
      }
      for (int j = 0; j < 3; ++j)
        if (r.across[j] >= 0 &&
            CGAL::side_of_oriented_circle(a, b, d, point_at[r.across[j]]) == CGAL::ON_POSITIVE_SIDE)
          failing.emplace_back(static_cast<int>(c), j);
    }
    // Only the cells at a grain sent back can have turned since; their edges go to Lawson
    // (move_in_place).
    while (!queue.empty()) {
      const int k = queue.back();
      queue.pop_back();
      auto fc = dt.incident_faces(vertex_at[k]), done = fc;
      do {
        if (dt.is_infinite(fc)) continue;
        const Row& r = rows[fc->info().index];
        if (CGAL::orientation(point_at[r.v[0]], point_at[r.v[1]], point_at[r.v[2]]) !=
                CGAL::LEFT_TURN &&
            !send_back(r))
          return "a cell inverted with its grains at their last centres";
      } while (++fc != done);
    }
    return nullptr;
  }

  // Sends the grains of an inverted cell back; false if all were back already.
  bool send_back(const Row& r) {
    bool any = false;
    for (const int k : r.v) {
      const int g = grain_at[k];
      if (back[g]) continue;
      back[g] = 1;
      sent_back.push_back(g);
      queue.push_back(k);
      point_at[k] = vertex_at[k]->point();
      any = true;
    }
    return any;
  }

  // Takes grain g's vertex to p by removal and insertion, not by CGAL's move: that inserts
  // first, so its two new faces land at the end of the storage and the two it frees in the
  // middle renumber every cell between. This way CGAL reuses the slots just freed: the
  // vertex and the faces keep their storage places. Throws if p is another grain's centre.
  void relocate(int g, const Point& p) {
    const VertexHandle u = handle[g];
    Delaunay::Locate_type lt;
    int li;
    const FaceHandle loc = dt.locate(p, lt, li, u->face());
    if (lt == Delaunay::VERTEX) {
      if (loc->vertex(li) == u) return;
      throw_same_centre(g, loc->vertex(li)->info().grain);
    }
    const VertexInfo info = u->info();
    auto w = dt.incident_vertices(u);
    while (dt.is_infinite(w)) ++w;
    const VertexHandle near = w;
    dt.remove(u);
    const VertexHandle v = dt.insert(p, near->face());
    v->info() = info;
    handle[g] = v;
  }

  // A hull vertex that turned reflex (moved inside the line of its hull neighbours) leaves the
  // hull: flip the infinite edge at it into the finite edge between its neighbours. Each flip
  // removes a hull vertex, so this ends. Returns the number of flips; track: push the edges
  // of the two faces for Lawson, note the vertices, and number the faces again (a finite and
  // an infinite face swapped roles).
  std::uint64_t flip_reflex_hull_vertices(bool track) {
    auto& tds = dt.tds();
    const VertexHandle inf = dt.infinite_vertex();
    std::uint64_t flips = 0;
    bool again = true;
    while (again) {
      again = false;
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
          const FaceHandle nb = f->neighbor(cw(i));
          tds.flip(f, cw(i));
          ++flips;
          if (track) {
            renumber = true;
            for (const FaceHandle h : {f, nb})
              for (int j = 0; j < 3; ++j) {
                stack.emplace_back(h, j);
                if (!dt.is_infinite(h->vertex(j))) changed.push_back(h->vertex(j));
              }
          }
          again = true;
          break;  // the circulator is stale
        }
      } while (++fc != done);
    }
    return flips;
  }

  bool hull_convex() const {
    bool left = false, right = false;
    auto hull = dt.incident_vertices(dt.infinite_vertex()), hull_done = hull;
    do {
      auto a = hull, b = hull, c = hull;
      ++b;
      ++c;
      ++c;
      const auto o = CGAL::orientation(a->point(), b->point(), c->point());
      left |= o == CGAL::LEFT_TURN;
      right |= o == CGAL::RIGHT_TURN;
    } while (++hull != hull_done);
    return !(left && right);
  }

  // Lawson from the edges on the stack, then the outer edges of each flipped quadrilateral.
  // track: note the quadrilaterals' vertices.
  const char* lawson(std::size_t n, std::uint64_t& flips, bool track) {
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
        if (track) changed.push_back(h->vertex(k));
      }
      if (track) changed.push_back(f->vertex(ccw(f->index(nb))));
      if (track) changed.push_back(f->vertex(cw(f->index(nb))));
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

  // Cell c's vertices and neighbours, in the mesh and in the flat arrays.
  void read_row(int c) {
    const FaceHandle f = face_at[c];
    Row& r = rows[c];
    for (int j = 0; j < 3; ++j) {
      mesh.vertices[c][j] = f->vertex(j)->info().grain;
      r.v[j] = f->vertex(j)->info().slot;
      const FaceHandle nb = f->neighbor(j);
      const int d = dt.is_infinite(nb) ? -1 : nb->info().index;
      mesh.neighbours[c][j] = d;
      r.across[j] = d > c ? nb->vertex(nb->index(f))->info().slot : -1;
    }
  }

  // Numbers the faces in storage order (mesh.previous: their last numbers); true when every
  // face kept its number or is new (then only the rows at the changed vertices differ).
  bool number_faces() {
    const std::size_t n = dt.number_of_faces();
    mesh.vertices.resize(n);
    mesh.neighbours.resize(n);
    mesh.previous.resize(n);
    bool same = n == rows.size();
    face_at.resize(n);
    rows.resize(n);
    int c = 0;
    for (auto f : dt.finite_face_handles()) {
      const int last = f->info().index;
      mesh.previous[c] = last;
      same &= last == c || last < 0;
      face_at[c] = f;
      f->info().index = c++;
    }
    return same;
  }

  void read_cells() {
    mesh.clear();
    vertex_at.clear();
    grain_at.clear();
    for (auto v : dt.finite_vertex_handles()) {
      v->info().slot = static_cast<int>(vertex_at.size());
      vertex_at.push_back(v);
      grain_at.push_back(v->info().grain);
    }
    number_faces();
    for (int c = 0; c < static_cast<int>(mesh.size()); ++c) read_row(c);
    flat = true;
  }

  // After move_in_place() on the flat arrays: the faces whose rows may have changed are those
  // at the changed vertices (a flipped or new face has all its vertices there, a face next to
  // it two). Flips keep the faces' storage places, hence their numbers; after a relocation or
  // a hull flip the faces are numbered again, and all rows read if numbers moved.
  void read_changed() {
    bool same_vertices = vertex_at.size() == dt.number_of_vertices();
    if (renumber) {  // CGAL's move keeps the vertex; check that the slots did not move
      std::size_t k = 0;
      for (auto v : dt.finite_vertex_handles())
        same_vertices &= k < vertex_at.size() && vertex_at[k++] == VertexHandle(v);
    }
    if (!same_vertices) return read_cells();
    // Cleared as read_cells() does (shapes() and the model size them again).
    mesh.shape.clear();
    mesh.status.clear();
    mesh.pressure.clear();
    mesh.solid_fraction.clear();
    mesh.volume_strain.clear();
    if (renumber && !number_faces()) {
      for (int c = 0; c < static_cast<int>(mesh.size()); ++c) read_row(c);
    } else {
      if (!renumber) std::iota(mesh.previous.begin(), mesh.previous.end(), 0);
      for (const VertexHandle u : changed) {
        auto fc = dt.incident_faces(u), done = fc;
        do
          if (!dt.is_infinite(fc)) read_row(fc->info().index);
        while (++fc != done);
      }
    }
    flat = true;
  }

  // The checkpoint. The kept triangulation is written slot by slot with CGAL's free lists, and
  // read back into the same storage order (compact_layout.h): the next update then flips,
  // removes and inserts exactly as the run that wrote it, and numbers the cells the same.
  void write_state(StateWriter& w) const {
    const auto& tds = dt.tds();
    const CompactLayout vl = CompactLayout::of(tds.vertices()), fl = CompactLayout::of(tds.faces());
    vl.write(w);
    fl.write(w);
    std::vector<double> xy(2 * vl.capacity);
    std::vector<int> vinfo(3 * vl.capacity, -1), fv(3 * fl.capacity, -1), fn(3 * fl.capacity, -1),
        findex(fl.capacity, -1);
    for (auto v = tds.vertices().begin(); v != tds.vertices().end(); ++v) {
      const int i = vl.slot(&*v);
      xy[2 * i] = v->point().x();
      xy[2 * i + 1] = v->point().y();
      vinfo[3 * i] = v->info().grain;
      vinfo[3 * i + 1] = v->info().slot;
      vinfo[3 * i + 2] = v->face() == FaceHandle() ? -1 : fl.slot(&*v->face());
    }
    for (auto f = tds.faces().begin(); f != tds.faces().end(); ++f) {
      const int i = fl.slot(&*f);
      for (int j = 0; j < 3; ++j) {
        if (f->vertex(j) != VertexHandle()) fv[3 * i + j] = vl.slot(&*f->vertex(j));
        if (f->neighbor(j) != FaceHandle()) fn[3 * i + j] = fl.slot(&*f->neighbor(j));
      }
      findex[i] = f->info().index;
    }
    w.put_doubles(xy);
    w.put_ints(vinfo);
    w.put_ints(fv);
    w.put_ints(fn);
    w.put_ints(findex);
    w.put_u64(static_cast<std::uint64_t>(tds.dimension() + 2));
    w.put_u64(vl.slot(&*dt.infinite_vertex()));
    const auto slots_of = [&](const auto& handles, const CompactLayout& l) {
      std::vector<int> out;
      out.reserve(handles.size());
      for (const auto& h : handles) out.push_back(l.slot(&*h));
      return out;
    };
    w.put_ints(slots_of(handle, vl));
    w.put_bool(flat);
    w.put_ints(flat ? slots_of(vertex_at, vl) : std::vector<int>());
    w.put_ints(flat ? grain_at : std::vector<int>());
    w.put_ints(flat ? slots_of(face_at, fl) : std::vector<int>());
    std::vector<int> row_ints;
    if (flat)
      for (const Row& r : rows) {
        row_ints.insert(row_ints.end(), r.v.begin(), r.v.end());
        row_ints.insert(row_ints.end(), r.across.begin(), r.across.end());
      }
    w.put_ints(row_ints);
    write_common(w);
  }

  // Into a fresh Impl (the caller swaps it in when this returns).
  void read_state(StateReader& r) {
    auto& tds = dt.tds();
    const CompactLayout vl = CompactLayout::read(r, "cells.vertex_slots"),
                        fl = CompactLayout::read(r, "cells.face_slots");
    const std::vector<double> xy = r.get_doubles("cells.vertex_points", 2 * vl.capacity);
    const std::vector<int> vinfo = r.get_ints("cells.vertex_info", 3 * vl.capacity),
                           fv = r.get_ints("cells.face_vertices", 3 * fl.capacity),
                           fn = r.get_ints("cells.face_neighbours", 3 * fl.capacity),
                           findex = r.get_ints("cells.face_index", fl.capacity);
    const std::uint64_t dimension_code = r.get_u64("cells.dimension");
    if (dimension_code > 4) r.fail("cells.dimension: not a dimension of a triangulation");
    const int dimension = static_cast<int>(dimension_code) - 2;
    const std::size_t infinite = r.get_u64("cells.infinite_vertex");
    vl.check_references(r, vinfo, 3, 2, 1, fl, "cells.vertex_info");
    fl.check_references(r, fv, 3, 0, 3, vl, "cells.face_vertices");
    fl.check_references(r, fn, 3, 0, 3, fl, "cells.face_neighbours");
    if (infinite >= vl.capacity || vl.is_free(static_cast<int>(infinite)))
      r.fail("cells.infinite_vertex: a slot that holds no vertex");
    const auto vat = vl.rebuild(tds.vertices());
    const auto fat = fl.rebuild(tds.faces());
    const auto vh = [&](int slot) { return slot < 0 ? VertexHandle() : vat[slot]; };
    const auto fh = [&](int slot) { return slot < 0 ? FaceHandle() : fat[slot]; };
    for (std::size_t i = 0; i < vl.capacity; ++i) {
      if (vl.is_free(static_cast<int>(i))) continue;
      vat[i]->set_point(Point(xy[2 * i], xy[2 * i + 1]));
      vat[i]->info() = VertexInfo{vinfo[3 * i], vinfo[3 * i + 1]};
      vat[i]->set_face(fh(vinfo[3 * i + 2]));
    }
    for (std::size_t i = 0; i < fl.capacity; ++i) {
      if (fl.is_free(static_cast<int>(i))) continue;
      for (int j = 0; j < 3; ++j) {
        fat[i]->set_vertex(j, vh(fv[3 * i + j]));
        fat[i]->set_neighbor(j, fh(fn[3 * i + j]));
      }
      fat[i]->info().index = findex[i];
    }
    tds.set_dimension(dimension);
    dt.set_infinite_vertex(vat[infinite]);
    const auto handles = [&](const std::vector<int>& slots, const auto& at, const CompactLayout& l,
                             const char* what) {
      std::vector<typename std::decay_t<decltype(at)>::value_type> out;
      out.reserve(slots.size());
      for (const int k : slots) {
        if (!l.holds(k)) r.fail(std::string(what) + ": a slot that holds no element");
        out.push_back(at[k]);
      }
      return out;
    };
    handle = handles(r.get_ints("cells.grain_vertices"), vat, vl, "cells.grain_vertices");
    flat = r.get_bool("cells.flat");
    vertex_at = handles(r.get_ints("cells.vertex_at"), vat, vl, "cells.vertex_at");
    grain_at = r.get_ints("cells.grain_at", vertex_at.size());
    face_at = handles(r.get_ints("cells.face_at"), fat, fl, "cells.face_at");
    const std::vector<int> row_ints = r.get_ints("cells.rows", 6 * face_at.size());
    rows.resize(face_at.size());
    for (std::size_t c = 0; c < rows.size(); ++c)
      for (int j = 0; j < 3; ++j) {
        rows[c].v[j] = row_ints[6 * c + j];
        rows[c].across[j] = row_ints[6 * c + 3 + j];
      }
    read_common(r);
  }

  void cell_shapes(std::span<const Vec2> centres, std::span<const double> radii) {
    const std::size_t n = mesh.size();
    mesh.shape.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const auto& v = mesh.vertices[c];
      mesh.shape[c] = triangle_cell({centres[v[0]], centres[v[1]], centres[v[2]]},
                                    {radii[v[0]], radii[v[1]], radii[v[2]]}, p.min_angle_deg,
                                    p.max_angle_deg, p.thickness);
    }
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
  Impl::check_inputs(centres, radii, velocities, dt);
  impl_->update(centres, radii, velocities, dt);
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

void LiquidCells2D::write_state(StateWriter& w) const {
  impl_->write_state(w);
}

void LiquidCells2D::read_state(StateReader& r) {
  auto fresh = std::make_unique<Impl>();
  fresh->p = impl_->p;
  fresh->read_state(r);
  impl_ = std::move(fresh);
}

void LiquidCells2D::reset() {
  Impl& m = *impl_;
  m.dt.clear();
  m.flat = false;
  m.handle.clear();
  m.reset_state();
}

}  // namespace mushy::dem::liquid
