// The remeshing step's node bookkeeping; see remesh_step.h.
#include "fem_service/backends/dealii/remesh_step.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <optional>
#include <stdexcept>

#include "fem_service/backends/dealii/die_contact.h"
#include "fem_service/backends/dealii/remesher.h"

namespace mushy::fem::capsule::internal {
namespace {

// Numbers the remeshing work folders of this process (several solvers may live in one).
std::atomic<unsigned> remesh_serial{0};

// The loop's positions with an even number of edges (what an all-quadrilateral mesh needs): the
// longest edge off the interface split at its midpoint when the count is odd. `split` is then
// the added node's place in the loop.
std::vector<Vec2> even_boundary(const std::vector<Vec2>& xs, const std::vector<unsigned>& loop,
                                const std::vector<char>& on_interface,
                                std::optional<std::size_t>& split) {
  std::vector<Vec2> boundary;
  for (const unsigned i : loop) boundary.push_back(xs[i]);
  if (loop.size() % 2 == 0) return boundary;
  std::size_t best = loop.size();
  double longest = -1.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const unsigned i = loop[k], j = loop[(k + 1) % loop.size()];
    if (on_interface[i] && on_interface[j]) continue;
    const double len = norm(xs[j] - xs[i]);
    if (len > longest) {
      longest = len;
      best = k;
    }
  }
  boundary.insert(boundary.begin() + static_cast<long>(best) + 1,
                  0.5 * (xs[loop[best]] + xs[loop[(best + 1) % loop.size()]]));
  split = best + 1;
  return boundary;
}

// The roles of the new mesh's nodes: old boundary nodes keep theirs; a node added on the edge
// between boundary vertices a and c (the split node, the subdivision fall-back's midpoints)
// takes what both ends share. Returns the new index of each old node (-1: not kept).
std::vector<int> carry_roles(const NodeRoles& old, std::size_t n_old, const RemeshResult& fresh,
                             std::size_t nb, std::optional<std::size_t> split, RemeshedMesh& out) {
  const std::size_t nv = fresh.vertices.size();
  NodeRoles& r = out.roles;
  r.on_axis.assign(nv, 0);
  r.on_interface.assign(nv, 0);
  r.reported.assign(nv, 0);
  r.contact.assign(nv, kNoDie);
  std::vector<int> new_of_old(n_old, -1);
  for (std::size_t i = 0; i < nb; ++i) {
    if (out.from[i] < 0) continue;
    const auto o = static_cast<unsigned>(out.from[i]);
    new_of_old[o] = static_cast<int>(i);
    r.on_axis[i] = old.on_axis[o];
    r.on_interface[i] = old.on_interface[o];
    r.reported[i] = old.reported[o];
    r.contact[i] = old.contact[o];
  }
  const auto on_edge = [&](std::size_t i, std::size_t a, std::size_t c) {
    r.on_axis[i] = r.on_axis[a] && r.on_axis[c];
    r.on_interface[i] = r.on_interface[a] && r.on_interface[c];
    r.contact[i] = r.contact[a] == r.contact[c] ? r.contact[a] : kNoDie;
  };
  if (split) on_edge(*split, *split - 1, (*split + 1) % nb);
  for (std::size_t k = 0; k < nb && !fresh.edge_midpoint.empty(); ++k)
    if (fresh.edge_midpoint[k] >= 0)
      on_edge(static_cast<std::size_t>(fresh.edge_midpoint[k]), k, (k + 1) % nb);
  return new_of_old;
}

// The chain in new indices, with the midpoints of its edges when there are any.
std::vector<unsigned> carry_chain(const std::vector<unsigned>& chain,
                                  const std::vector<int>& new_of_old, const RemeshResult& fresh,
                                  std::size_t nb) {
  std::vector<unsigned> new_chain;
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const auto c = static_cast<unsigned>(new_of_old[chain[k]]);
    new_chain.push_back(c);
    if (k + 1 == chain.size() || fresh.edge_midpoint.empty()) continue;
    const auto d = static_cast<unsigned>(new_of_old[chain[k + 1]]);
    const std::size_t edge = (c + 1) % nb == d ? c : d;
    if (fresh.edge_midpoint[edge] >= 0)
      new_chain.push_back(static_cast<unsigned>(fresh.edge_midpoint[edge]));
  }
  return new_chain;
}

}  // namespace

std::vector<unsigned> boundary_loop(const std::vector<std::array<unsigned, 2>>& boundary_edges,
                                    const std::vector<Vec2>& x) {
  std::vector<std::array<int, 2>> next(x.size(), {-1, -1});
  for (const auto& [i, j] : boundary_edges) {
    (next[i][0] < 0 ? next[i][0] : next[i][1]) = static_cast<int>(j);
    (next[j][0] < 0 ? next[j][0] : next[j][1]) = static_cast<int>(i);
  }
  unsigned start = 0;
  while (start < next.size() && next[start][0] < 0) ++start;
  std::vector<unsigned> loop{start};
  int prev = -1, at = static_cast<int>(start);
  for (;;) {
    const auto& nb = next[static_cast<unsigned>(at)];
    if (nb[1] < 0) throw std::logic_error("capsule mesh: a boundary vertex with one boundary edge");
    const int to = nb[0] != prev ? nb[0] : nb[1];
    if (to == static_cast<int>(start)) break;
    loop.push_back(static_cast<unsigned>(to));
    prev = at;
    at = to;
    if (loop.size() > next.size())
      throw std::logic_error("capsule mesh: the boundary is not a single closed loop");
  }
  double area = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Vec2 a = x[loop[k]], b = x[loop[(k + 1) % loop.size()]];
    area += a.x * b.y - b.x * a.y;
  }
  if (area < 0.0) std::reverse(loop.begin(), loop.end());
  return loop;
}

RemeshedMesh remesh_inside_boundary(const std::vector<Vec2>& xs, const std::vector<unsigned>& loop,
                                    const NodeRoles& roles, double element_size,
                                    const std::string& mesher) {
  std::optional<std::size_t> split;
  RemeshRequest request;
  request.boundary = even_boundary(xs, loop, roles.on_interface, split);
  request.element_size = element_size;
  request.mesher = mesher;
  request.work_dir =
      std::filesystem::temp_directory_path() / ("mushy-remesh-" + std::to_string(::getpid()) + "-" +
                                                std::to_string(remesh_serial.fetch_add(1)));
  const RemeshResult fresh = remesh_with_gmsh(request);

  // A boundary vertex's new index is its place in the loop; the split node and the inner nodes
  // are new.
  RemeshedMesh out;
  const std::size_t nb = request.boundary.size();
  out.from.assign(fresh.vertices.size(), -1);
  for (std::size_t b = 0, k = 0; b < nb; ++b)
    if (b != split) out.from[b] = static_cast<int>(loop[k++]);
  const std::vector<int> new_of_old = carry_roles(roles, xs.size(), fresh, nb, split, out);
  out.roles.chain = carry_chain(roles.chain, new_of_old, fresh, nb);
  out.vertices = fresh.vertices;
  out.cells = fresh.cells;
  return out;
}

}  // namespace mushy::fem::capsule::internal
