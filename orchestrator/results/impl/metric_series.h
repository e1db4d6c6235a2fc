// The per-increment metric series of a results file (/metrics, one dataset per column of
// kMetricColumns) and the rows the writer stores in them. Private to mushy_results; layout in
// docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/coupling_record.h"
#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/metrics.h"
#include "orchestrator/results/run_info.h"

namespace mushy::results::internal {

class MetricSeries {
 public:
  MetricSeries() = default;  // no /metrics yet
  // Creates /metrics with an empty series per column.
  static MetricSeries create(hid_t file);
  // The /metrics of an existing file whose first `rows` rows are kept; a series the file
  // predates is created with NaN in those rows (as for a quantity not measured).
  static MetricSeries open(hid_t file, uint64_t rows);

  // One row in every series, /metrics/increment last: it marks the row complete.
  void append(const MetricRow& row);

 private:
  void add(const MetricColumn& col);

  Handle group_;
  std::vector<AppendableDataset> series_;  // in the order of kMetricColumns
};

// Row 0: what the packed state tells (the rest NaN). capsule: the run has an interface;
// remeshes: store iface.remeshes; dies_known: the FEM setup reply gave the die positions.
MetricRow setup_row(const mushy::v1::InterfaceState& iface, const mushy::v1::PackingReport& p,
                    bool capsule, bool remeshes, bool dies_known);

// The row of one coupled increment (without its coupling_* columns: set_coupling).
MetricRow increment_row(const mushy::v1::InterfaceState& iface, const mushy::v1::DemReport& report,
                        const IncrementTimes& t, bool capsule, bool remeshes);

// The coupling_* columns of a two-way increment.
void set_coupling(MetricRow& row, const CouplingRecord& c);

}  // namespace mushy::results::internal
