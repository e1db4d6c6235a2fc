#pragma once
// The exchange of pressure between neighbouring liquid cells [5.2, 5.3 / 6.2, 6.3]:
//   P'_k  = (S_k P_k + S_m P_m) / (S_k + S_m)        (the pair mixed at its mean)
//   P''_m = Σ_k L_k P'_k / Σ_k L_k                    (weighted by the open gaps)
// written as P''_m = P_m + Σ_k L_k (P'_k − P_m) / Σ_k L_k (the scan's "+ P_m"; a literal
// "Σ L_k P'_k / Σ L_k + P_m" would double a uniform pressure every step). A cell with no open
// gap (Σ L_k = 0) keeps its pressure. Jacobi: every P'' uses the P of the previous sweep.
//
// What it conserves, exactly:
// * a uniform pressure stays uniform, and P''_m is a convex combination of P_m and its
//   neighbours' P (a discrete maximum principle: no new extrema);
// * Σ S P over the cells is conserved when every non-held cell has the same Σ_k L_k and no
//   held neighbours (the flux m←k is L_k S_m S_k (P_k − P_m)/((S_k+S_m) Σ L), antisymmetric
//   only if Σ L is the same on both sides), e.g. two cells alone, or a periodic regular
//   lattice; in general it is NOT conserved (the per-cell normalisation by Σ_k L_k breaks the
//   pair symmetry), and held (free-surface) cells are sinks/sources.
#include <array>
#include <vector>

namespace mushy::dem::liquid {

// neighbours[m][j]: the cell across facet j of m, or -1 for a wall (no exchange); open[m][j]:
// L on that facet; size[m]: S_m; held[m] != 0: the cell keeps its pressure (free surface) but
// still serves as a neighbour. p is updated in place; scratch is resized as needed.
template <int N>
void exchange_pressure(const std::vector<std::array<int, N>>& neighbours,
                       const std::vector<std::array<double, N>>& open,
                       const std::vector<double>& size, const std::vector<char>& held,
                       std::vector<double>& p, int sweeps, std::vector<double>& scratch);

}  // namespace mushy::dem::liquid
