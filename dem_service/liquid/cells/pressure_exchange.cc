#include "dem_service/liquid/cells/pressure_exchange.h"

#include <cstddef>
#include <stdexcept>

namespace mushy::dem::liquid {

template <int N>
void exchange_pressure(const std::vector<std::array<int, N>>& neighbours,
                       const std::vector<std::array<double, N>>& open,
                       const std::vector<double>& size, const std::vector<char>& held,
                       std::vector<double>& p, int sweeps, std::vector<double>& scratch) {
  const std::size_t n = p.size();
  if (neighbours.size() != n || open.size() != n || size.size() != n || held.size() != n)
    throw std::invalid_argument(
        "exchange_pressure: neighbours, open, size and held must have "
        "one entry per cell (the size of p)");
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    scratch.assign(p.begin(), p.end());
    for (std::size_t m = 0; m < n; ++m) {
      if (held[m]) continue;
      double sum_l = 0.0, sum = 0.0;
      for (int j = 0; j < N; ++j) {
        const int k = neighbours[m][j];
        const double l = open[m][j];
        if (k < 0 || !(l > 0.0)) continue;
        const double s_m = size[m], s_k = size[k];
        const double mixed = (s_k * scratch[k] + s_m * scratch[m]) / (s_k + s_m);  // [5.3]
        sum_l += l;
        sum += l * (mixed - scratch[m]);
      }
      if (sum_l > 0.0) p[m] = scratch[m] + sum / sum_l;  // [5.2]
    }
  }
}

template void exchange_pressure<3>(const std::vector<std::array<int, 3>>&,
                                   const std::vector<std::array<double, 3>>&,
                                   const std::vector<double>&, const std::vector<char>&,
                                   std::vector<double>&, int, std::vector<double>&);
template void exchange_pressure<4>(const std::vector<std::array<int, 4>>&,
                                   const std::vector<std::array<double, 4>>&,
                                   const std::vector<double>&, const std::vector<char>&,
                                   std::vector<double>&, int, std::vector<double>&);

}  // namespace mushy::dem::liquid
