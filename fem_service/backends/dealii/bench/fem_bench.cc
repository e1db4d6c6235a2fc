// fem_dealii_bench: wall time of the capsule FEM per increment and per Newton iteration, the
// shares of assembly and linear solve, on three meshes, for the default case's 50 % stroke in
// 50 increments. A measurement, not a test: run it by hand (target fem_dealii_bench).
#include <chrono>
#include <cstdio>

#include "fem_service/backends/dealii/capsule_solver.h"

int main() {
  using namespace mushy::fem::capsule;
  for (const double h : {1e-3, 0.5e-3, 0.25e-3}) {
    Parameters p;  // the default capsule: 10 x 10 mm magnet, 14 x 14 mm capsule, m = 0.25
    p.mesh.element_size = h;
    CapsuleSolver s(p);
    double assembly = 0, solve = 0;
    unsigned iterations = 0;
    IncrementReport last;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 1; k <= 50; ++k) {
      last = s.advance_to(0.01 * k);
      assembly += last.assembly_seconds;
      solve += last.solve_seconds;
      iterations += last.newton_iterations;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "element %.2f mm: %zu cells, %zu dofs; 50 %% in %.2f s = %.1f ms/increment, %.2f "
        "ms/iteration (%u iterations); assembly %.0f %%, solve %.0f %%; load %.1f N, magnet "
        "pressure %.2f MPa, mesh quality %.2f\n",
        h * 1e3, s.n_cells(), s.n_dofs(), wall, 1e3 * wall / 50, 1e3 * wall / iterations,
        iterations, 100 * assembly / wall, 100 * solve / wall, last.die_load,
        last.magnet_pressure / 1e6, last.mesh_quality);
  }
}
