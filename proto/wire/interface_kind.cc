#include "proto/wire/interface_kind.h"

#include <stdexcept>

namespace mushy::wire {
namespace {

const char* kExpected =
    "expected the meridian profile (InterfaceState.meridian = true, protocol version 2): "
    "x = ρ >= 0 from the axis at the bottom to the axis at the top, counter-clockwise in (ρ, z)";

}  // namespace

void check_interface_kind(const v1::InterfaceState& s, bool axisymmetric,
                          const std::string& where) {
  if (s.coords_size() == 0) return;
  if (!axisymmetric) {
    if (s.meridian())
      throw std::invalid_argument(where +
                                  ": a plane-strain run needs the whole section as a closed "
                                  "polygon, got a meridian profile (InterfaceState.meridian)");
    return;
  }
  if (!s.meridian())
    throw std::invalid_argument(where + ": the axisymmetric interface is a whole section " +
                                "(protocol version 1, InterfaceState.meridian unset); " +
                                kExpected);
  const int m = s.coords_size() / 2;
  auto rho = [&](int k) { return s.coords(2 * k); };
  auto z = [&](int k) { return s.coords(2 * k + 1); };
  if (s.coords_size() % 2 != 0 || m < 2)
    throw std::invalid_argument(where + ": the meridian profile needs at least 2 nodes as ρ, z " +
                                "pairs, got " + std::to_string(s.coords_size()) + " values");
  if (rho(0) != 0.0 || rho(m - 1) != 0.0)
    throw std::invalid_argument(where + ": the meridian profile must start and end on the axis " +
                                "(ρ = 0), got ρ = " + std::to_string(rho(0)) + " and " +
                                std::to_string(rho(m - 1)) + " m; " + kExpected);
  double area2 = 0.0;  // of the profile closed along the axis, whose edge adds nothing
  for (int k = 0; k < m; ++k) {
    if (!(rho(k) >= 0.0))
      throw std::invalid_argument(where + ": node " + std::to_string(k) +
                                  " of the meridian profile has ρ = " + std::to_string(rho(k)) +
                                  " < 0; " + kExpected);
    if (k + 1 < m) area2 += rho(k) * z(k + 1) - rho(k + 1) * z(k);
  }
  if (!(area2 > 0.0))
    throw std::invalid_argument(where + ": the meridian profile does not run counter-clockwise " +
                                "(from the axis at the bottom to the axis at the top)");
  if (s.segments_size() == 0) return;
  bool chain = s.segments_size() == 2 * (m - 1);
  for (int k = 0; chain && k + 1 < m; ++k)
    chain = s.segments(2 * k) == static_cast<unsigned>(k) &&
            s.segments(2 * k + 1) == static_cast<unsigned>(k + 1);
  if (!chain)
    throw std::invalid_argument(where + ": the meridian profile's segments must be its " +
                                std::to_string(m - 1) + " consecutive pairs (k, k + 1), got " +
                                std::to_string(s.segments_size() / 2) + " pairs");
}

}  // namespace mushy::wire
