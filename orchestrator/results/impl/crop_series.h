// The crop rectangle of every increment in a results file (/crop/rectangle). Private to
// mushy_results; layout in docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <optional>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {

class CropSeries {
 public:
  CropSeries() = default;  // nothing stored yet
  // The /crop of an existing file (none: an empty series).
  static CropSeries open(hid_t file);

  // Throws std::invalid_argument unless the report's crop rectangle is x0, y0, x1, y1 or none.
  static void check(const mushy::v1::DemReport& report);

  // The report's rectangle (NaN without), creating /crop at the first.
  void append(hid_t file, const mushy::v1::DemReport& report);

 private:
  std::optional<AppendableDataset> rectangle_;
};

}  // namespace mushy::results::internal
