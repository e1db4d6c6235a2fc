#include "orchestrator/results/impl/coupling_series.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace mushy::results::internal {

void CouplingSeries::check(const CouplingRecord& r, uint64_t increment, size_t width) {
  const std::string where =
      "append_increment: the CouplingRecord of increment " + std::to_string(increment);
  if (r.iterations == 0) {
    throw std::invalid_argument(where +
                                " has 0 iterations; a coupled increment takes at least "
                                "one FEM+DEM exchange (pass no record for an uncoupled "
                                "increment)");
  }
  if (!r.history.empty() && r.history.size() != r.iterations) {
    throw std::invalid_argument(where + " has " + std::to_string(r.history.size()) +
                                " history entries for " + std::to_string(r.iterations) +
                                " iterations; expected one per iterate or none");
  }
  if (r.pressure.empty()) {
    throw std::invalid_argument(where +
                                " has no pressure; expected what the FEM took (1 value = mean, "
                                "or one per segment)");
  }
  if (width != 0 && r.pressure.size() != width) {
    throw std::invalid_argument(where + " has " + std::to_string(r.pressure.size()) +
                                " pressure values; the run's first record had " +
                                std::to_string(width) +
                                " (the width of /coupling/pressure is fixed by it)");
  }
}

CouplingSeries CouplingSeries::create(hid_t file, size_t width) {
  create_group(file, "coupling");
  AppendableDataset pressure(file, "/coupling/pressure", {hsize_t{width}}, H5T_IEEE_F64LE,
                             H5T_NATIVE_DOUBLE, 64);
  write_attribute(pressure.id(), "unit", std::string("Pa"));
  AppendableDataset increment(file, "/coupling/increment", {}, H5T_STD_U32LE, H5T_NATIVE_UINT32,
                              256);
  AppendableDataset history(file, "/coupling/history", {5}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 256);
  return CouplingSeries(std::move(pressure), std::move(increment), std::move(history));
}

CouplingSeries::CouplingSeries(AppendableDataset pressure, AppendableDataset increment,
                               AppendableDataset history)
    : pressure_(std::move(pressure)),
      increment_(std::move(increment)),
      history_(std::move(history)) {}

std::optional<CouplingSeries> CouplingSeries::open(hid_t file) {
  if (!exists(file, "coupling/pressure")) return std::nullopt;
  return CouplingSeries(AppendableDataset::open(file, "/coupling/pressure", H5T_NATIVE_DOUBLE),
                        AppendableDataset::open(file, "/coupling/increment", H5T_NATIVE_UINT32),
                        AppendableDataset::open(file, "/coupling/history", H5T_NATIVE_DOUBLE));
}

void CouplingSeries::append(uint64_t increment, const CouplingRecord& r) {
  pressure_.append(r.pressure.data());
  for (size_t i = 0; i < r.history.size(); ++i) {
    const double row[5] = {static_cast<double>(increment), static_cast<double>(i + 1),
                           r.history[i].pressure_residual, r.history[i].displacement_change,
                           r.history[i].pressure_difference};
    history_.append(row);
  }
  // Last: a row of /coupling/increment marks the record complete (as /metrics/increment does).
  const uint32_t k = static_cast<uint32_t>(increment);
  increment_.append(&k);
}

double mean_pressure(const CouplingRecord& r) {
  double sum = 0;
  for (double p : r.pressure) sum += p;
  return sum / static_cast<double>(r.pressure.size());
}

}  // namespace mushy::results::internal
