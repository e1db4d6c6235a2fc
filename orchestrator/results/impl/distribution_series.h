// The per-increment grid of the alignment A over the billet in a results file (/distribution:
// alignment, count, bounds, and solid_fraction once a Distribution carries one per cell).
// Private to mushy_results; layout in docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <optional>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {

class DistributionSeries {
 public:
  DistributionSeries() = default;  // nothing stored yet
  // The /distribution of an existing file (none: an empty series).
  static DistributionSeries open(hid_t file);

  // Throws std::invalid_argument unless d is empty (nx * ny = 0) or has one alignment and count
  // (and solid fraction, or none) per cell of the grid of the rows stored before.
  void check(const mushy::v1::Distribution& d) const;

  // The row of one increment: d, or NaN (count 0) when d is empty. /distribution is created at
  // the first non-empty grid with `rows_before` rows of NaN before it; solid_fraction at the
  // first d that has it, earlier rows NaN.
  void append(hid_t file, const mushy::v1::Distribution& d, uint64_t rows_before);

 private:
  void create(hid_t file, const mushy::v1::Distribution& d, uint64_t rows_before);
  void create_solid_fraction(hid_t file);

  std::optional<AppendableDataset> alignment_, count_, bounds_, solid_fraction_;
  uint32_t nx_ = 0, ny_ = 0;
};

}  // namespace mushy::results::internal
