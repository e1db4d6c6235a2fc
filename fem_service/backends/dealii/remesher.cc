#include "fem_service/backends/dealii/remesher.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace mushy::fem::capsule {
namespace {

// Runs `mesher -2 -format msh2 geo -o msh` with its output in log; returns the exit status.
int run_mesher(const std::string& mesher, const std::filesystem::path& geo,
               const std::filesystem::path& msh, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> args{mesher, "-2",         "-format", "msh2",      "-nt",
                                "1",    geo.string(), "-o",      msh.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, mesher.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error("remeshing: cannot start the mesher '" + mesher +
                             "' (install the Debian package gmsh, or set fem.mesher)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("remeshing: waitpid failed");
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

void write_geo(const std::filesystem::path& geo, const RemeshRequest& r, int algorithm,
               double size_factor, bool subdivide) {
  std::ofstream f(geo);
  f.precision(17);
  f << "Mesh.Algorithm = " << algorithm << ";\n"
    << "Mesh.RecombineAll = 1;\nMesh.RecombinationAlgorithm = 1;\n"  // Blossom
    << "Mesh.Smoothing = 5;\nMesh.MeshSizeExtendFromBoundary = 1;\n"
    << "Mesh.MeshSizeFromPoints = 1;\nMesh.MeshSizeFromCurvature = 0;\n";
  if (subdivide) f << "Mesh.SubdivisionAlgorithm = 1;\n";  // every element split into quads
  const std::size_t n = r.boundary.size();
  for (std::size_t k = 0; k < n; ++k) {
    // The point's size: its edges' mean length where that is finer than the target, so the
    // inside grades away from crowded boundary stretches.
    const Vec2 p = r.boundary[k];
    const double la = norm(p - r.boundary[(k + n - 1) % n]), lb = norm(r.boundary[(k + 1) % n] - p);
    const double target = size_factor * r.element_size;
    const double size = std::min(target, std::max(0.5 * (la + lb), 1e-3 * target));
    f << "Point(" << k + 1 << ") = {" << p.x << ", " << p.y << ", 0, " << size << "};\n";
  }
  for (std::size_t k = 0; k < n; ++k)
    f << "Line(" << k + 1 << ") = {" << k + 1 << ", " << (k + 1) % n + 1 << "};\n";
  f << "Transfinite Curve{1:" << n << "} = 2;\n";  // each boundary edge stays one mesh edge
  f << "Curve Loop(1) = {1:" << n << "};\nPlane Surface(1) = {1};\n";
}

struct Msh {
  std::map<long, Vec2> nodes;
  std::vector<std::array<long, 4>> quads;
  std::size_t triangles = 0;
};

Msh read_msh2(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("remeshing: the mesher wrote no " + path.string());
  Msh m;
  std::string line;
  while (std::getline(f, line)) {
    if (line == "$Nodes") {
      std::size_t n = 0;
      f >> n;
      for (std::size_t k = 0; k < n; ++k) {
        long id;
        double x, y, z;
        f >> id >> x >> y >> z;
        m.nodes[id] = {x, y};
      }
    } else if (line == "$Elements") {
      std::size_t n = 0;
      f >> n;
      std::getline(f, line);
      for (std::size_t k = 0; k < n; ++k) {
        std::getline(f, line);
        std::istringstream s(line);
        long id, type, ntags;
        s >> id >> type >> ntags;
        for (long t = 0; t < ntags; ++t) {
          long tag;
          s >> tag;
        }
        if (type == 2) ++m.triangles;
        if (type != 3) continue;
        std::array<long, 4> q{};
        for (auto& v : q) s >> v;
        m.quads.push_back(q);
      }
    }
  }
  return m;
}

double signed_area(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return 0.5 * (cross(c - a, d - b));
}

}  // namespace

RemeshResult remesh_with_gmsh(const RemeshRequest& r) {
  const std::size_t n = r.boundary.size();
  if (n < 4 || n % 2 != 0)
    throw std::invalid_argument(
        "remeshing: the boundary loop needs an even number (>= 4) of "
        "edges for an all-quadrilateral mesh; it has " +
        std::to_string(n));
  std::filesystem::create_directories(r.work_dir);
  std::string why;
  // Frontal-Delaunay first (best quads), then Delaunay and MeshAdapt; Blossom can still leave a
  // few triangles on an awkward boundary, and a slightly different inner size usually avoids it.
  // The last resort splits every element into quads (always all-quad) at twice the size: each
  // boundary edge then gains its midpoint (RemeshResult::edge_midpoint).
  struct Attempt {
    int algorithm;
    double size_factor;
    bool subdivide;
  };
  std::vector<Attempt> attempts;
  for (const double f : {1.0, 0.85, 1.2, 0.7})
    for (const int algorithm : {6, 5, 1}) attempts.push_back({algorithm, f, false});
  if (r.allow_edge_midpoints) attempts.push_back({6, 2.0, true});
  for (const auto& [algorithm, size_factor, subdivide] : attempts) {
    const auto geo = r.work_dir / "capsule.geo", msh = r.work_dir / "capsule.msh",
               log = r.work_dir / "gmsh.log";
    std::filesystem::remove(msh);
    write_geo(geo, r, algorithm, size_factor, subdivide);
    const int status = run_mesher(r.mesher, geo, msh, log);
    if (status != 0) {
      why = "gmsh exited with status " + std::to_string(status);
      continue;
    }
    const Msh m = read_msh2(msh);
    if (m.triangles > 0 || m.quads.empty()) {
      why = "gmsh left " + std::to_string(m.triangles) + " triangles";
      continue;
    }
    // Boundary nodes keep their indices: match gmsh's nodes to them by position.
    RemeshResult out;
    out.vertices = r.boundary;
    std::map<long, unsigned> index;
    double scale = 0.0;
    for (const Vec2 p : r.boundary) scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
    const double tol = 1e-9 * scale;
    std::map<std::pair<long long, long long>, unsigned> by_position;
    const auto key = [&](Vec2 p) {
      return std::make_pair(std::llround(p.x / tol), std::llround(p.y / tol));
    };
    for (unsigned k = 0; k < n; ++k) by_position[key(r.boundary[k])] = k;
    out.edge_midpoint.assign(n, -1);
    std::map<std::pair<long long, long long>, unsigned> midpoint_of;
    if (subdivide)
      for (unsigned k = 0; k < n; ++k)
        midpoint_of[key(0.5 * (r.boundary[k] + r.boundary[(k + 1) % n]))] = k;
    for (const auto& [id, p] : m.nodes) {
      const auto it = by_position.find(key(p));
      if (it != by_position.end()) {
        index[id] = it->second;
      } else {
        // A node within tolerance of a boundary node but not on the rounding grid's cell.
        bool found = false;
        for (unsigned k = 0; k < n && !found; ++k)
          if (norm(p - r.boundary[k]) <= tol) {
            index[id] = k;
            found = true;
          }
        if (!found) {
          index[id] = static_cast<unsigned>(out.vertices.size());
          const auto mid = midpoint_of.find(key(p));
          if (mid != midpoint_of.end())
            out.edge_midpoint[mid->second] = static_cast<int>(index[id]);
          out.vertices.push_back(p);
        }
      }
    }
    bool ok = true;
    for (const auto& q : m.quads) {
      std::array<unsigned, 4> c{index.at(q[0]), index.at(q[1]), index.at(q[2]), index.at(q[3])};
      if (signed_area(out.vertices[c[0]], out.vertices[c[1]], out.vertices[c[2]],
                      out.vertices[c[3]]) < 0.0)
        std::swap(c[1], c[3]);
      if (signed_area(out.vertices[c[0]], out.vertices[c[1]], out.vertices[c[2]],
                      out.vertices[c[3]]) <= 0.0)
        ok = false;
      out.cells.push_back({c[0], c[1], c[3], c[2]});  // counter-clockwise -> deal.II order
    }
    if (!ok) {
      why = "gmsh made a degenerate quadrilateral";
      continue;
    }
    std::vector<char> in_cell(out.vertices.size(), 0);
    for (const auto& c : out.cells)
      for (const unsigned v : c) in_cell[v] = 1;
    if (std::find(in_cell.begin(), in_cell.end(), 0) != in_cell.end()) {
      why = "gmsh left a node outside every quadrilateral";
      continue;
    }
    std::vector<char> used(n, 0);
    for (const auto& [id, k] : index)
      if (k < n) used[k] = 1;
    if (std::find(used.begin(), used.end(), 0) != used.end()) {
      why = "gmsh did not keep every boundary node";
      continue;
    }
    if (subdivide && std::count(out.edge_midpoint.begin(), out.edge_midpoint.end(), -1) > 0) {
      why = "the subdivided mesh lost a boundary edge's midpoint";
      continue;
    }
    out.algorithm = algorithm == 6 ? "frontal-delaunay" : algorithm == 5 ? "delaunay" : "meshadapt";
    if (subdivide) out.algorithm += " + subdivision";
    out.size_factor = size_factor;
    std::filesystem::remove_all(r.work_dir);
    return out;
  }
  throw std::runtime_error("remeshing failed: " + why + " (files kept in " + r.work_dir.string() +
                           ")");
}

}  // namespace mushy::fem::capsule
