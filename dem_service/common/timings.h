#pragma once
// Where a DEM step's wall time goes (s), the same phases in both engines.

namespace mushy::dem {

struct Timings {
  double neighbour = 0.0, contact = 0.0, liquid = 0.0, integrate = 0.0, total = 0.0;
};

}  // namespace mushy::dem
