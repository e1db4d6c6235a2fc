// The /coupling group of a results file: the pressure the FEM took at every increment with a
// CouplingRecord and the residuals of every iterate. Private to mushy_results; layout in
// docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <optional>

#include "orchestrator/results/coupling_record.h"
#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {

class CouplingSeries {
 public:
  // Throws std::invalid_argument unless the record can be stored: at least one iterate, a
  // history of one entry per iterate (or none), a non-empty pressure of `width` values (any
  // width when width is 0, i.e. no record stored yet).
  static void check(const CouplingRecord& r, uint64_t increment, size_t width);

  // Creates /coupling for pressure rows of `width` values.
  static CouplingSeries create(hid_t file, size_t width);
  // The /coupling of an existing file; none when it has no /coupling.
  static std::optional<CouplingSeries> open(hid_t file);

  // A checked record of `increment`.
  void append(uint64_t increment, const CouplingRecord& r);
  size_t width() const { return static_cast<size_t>(pressure_.row_size()); }

 private:
  CouplingSeries(AppendableDataset pressure, AppendableDataset increment,
                 AppendableDataset history);
  AppendableDataset pressure_, increment_, history_;
};

// The mean of the record's pressure (what the FEM took, Pa) for /metrics/coupling_pressure.
double mean_pressure(const CouplingRecord& r);

}  // namespace mushy::results::internal
