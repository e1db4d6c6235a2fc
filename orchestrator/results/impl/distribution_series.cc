#include "orchestrator/results/impl/distribution_series.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "orchestrator/results/impl/metrics.h"

namespace mushy::results::internal {

DistributionSeries DistributionSeries::open(hid_t file) {
  DistributionSeries s;
  if (!exists(file, "distribution")) return s;
  Handle g = open_group(file, "distribution");
  s.nx_ = static_cast<uint32_t>(read_uint64_attribute(g.get(), "nx"));
  s.ny_ = static_cast<uint32_t>(read_uint64_attribute(g.get(), "ny"));
  s.alignment_ = AppendableDataset::open(g.get(), "alignment", H5T_NATIVE_DOUBLE);
  s.count_ = AppendableDataset::open(g.get(), "count", H5T_NATIVE_UINT32);
  s.bounds_ = AppendableDataset::open(g.get(), "bounds", H5T_NATIVE_DOUBLE);
  if (exists(g.get(), "solid_fraction")) {
    s.solid_fraction_ = AppendableDataset::open(g.get(), "solid_fraction", H5T_NATIVE_DOUBLE);
  }
  return s;
}

void DistributionSeries::check(const mushy::v1::Distribution& d) const {
  const size_t cells = size_t{d.nx()} * d.ny();
  if (cells > 0 && (static_cast<size_t>(d.alignment_size()) != cells ||
                    static_cast<size_t>(d.count_size()) != cells)) {
    throw std::invalid_argument("append_increment: Distribution is " + std::to_string(d.nx()) +
                                " x " + std::to_string(d.ny()) + " but has " +
                                std::to_string(d.alignment_size()) + " alignment and " +
                                std::to_string(d.count_size()) + " count values");
  }
  if (cells > 0 && !d.solid_fraction().empty() &&
      static_cast<size_t>(d.solid_fraction_size()) != cells) {
    throw std::invalid_argument(
        "append_increment: Distribution is " + std::to_string(d.nx()) + " x " +
        std::to_string(d.ny()) + " but has " + std::to_string(d.solid_fraction_size()) +
        " solid_fraction values; expected one per cell (" + std::to_string(cells) + ") or none");
  }
  if (alignment_ && cells > 0 && (d.nx() != nx_ || d.ny() != ny_)) {
    throw std::invalid_argument("append_increment: the distribution grid changed from " +
                                std::to_string(nx_) + " x " + std::to_string(ny_) + " to " +
                                std::to_string(d.nx()) + " x " + std::to_string(d.ny()));
  }
}

void DistributionSeries::append(hid_t file, const mushy::v1::Distribution& d,
                                uint64_t rows_before) {
  const size_t cells = size_t{d.nx()} * d.ny();
  if (!alignment_ && cells > 0) create(file, d, rows_before);
  if (alignment_ && !solid_fraction_ && cells > 0 && !d.solid_fraction().empty()) {
    create_solid_fraction(file);
  }
  if (solid_fraction_) {
    if (cells > 0 && !d.solid_fraction().empty()) {
      solid_fraction_->append(d.solid_fraction().data());
    } else {
      const std::vector<double> nan_grid(solid_fraction_->row_size(), kNaN);
      solid_fraction_->append(nan_grid.data());
    }
  }
  if (!alignment_) return;
  if (cells > 0) {
    alignment_->append(d.alignment().data());
    count_->append(d.count().data());
    const double bounds[4] = {d.x0(), d.y0(), d.x1(), d.y1()};
    bounds_->append(bounds);
  } else {
    const std::vector<double> nan_grid(alignment_->row_size(), kNaN), nan_bounds(4, kNaN);
    const std::vector<uint32_t> zero_grid(alignment_->row_size(), 0);
    alignment_->append(nan_grid.data());
    count_->append(zero_grid.data());
    bounds_->append(nan_bounds.data());
  }
}

// At the first non-empty grid, back-filling the earlier increments.
void DistributionSeries::create(hid_t file, const mushy::v1::Distribution& d,
                                uint64_t rows_before) {
  nx_ = d.nx();
  ny_ = d.ny();
  const size_t cells = size_t{nx_} * ny_;
  Handle g = create_group(file, "distribution");
  write_attribute(g.get(), "nx", nx_);
  write_attribute(g.get(), "ny", ny_);
  const std::vector<hsize_t> grid{ny_, nx_};
  alignment_.emplace(g.get(), "alignment", grid, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 16);
  count_.emplace(g.get(), "count", grid, H5T_STD_U32LE, H5T_NATIVE_UINT32, 16);
  bounds_.emplace(g.get(), "bounds", std::vector<hsize_t>{4}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  64);
  write_attribute(bounds_->id(), "unit", std::string("m"));
  const std::vector<double> nan_grid(cells, kNaN), nan_bounds(4, kNaN);
  const std::vector<uint32_t> zero_grid(cells, 0);
  for (uint64_t i = 0; i < rows_before; ++i) {
    alignment_->append(nan_grid.data());
    count_->append(zero_grid.data());
    bounds_->append(nan_bounds.data());
  }
}

// Per cell, at the first distribution that has it: the rows before NaN.
void DistributionSeries::create_solid_fraction(hid_t file) {
  Handle g = open_group(file, "distribution");
  solid_fraction_.emplace(g.get(), "solid_fraction", std::vector<hsize_t>{ny_, nx_}, H5T_IEEE_F64LE,
                          H5T_NATIVE_DOUBLE, 16);
  const std::vector<double> nan_grid(size_t{nx_} * ny_, kNaN);
  for (hsize_t i = 0; i < alignment_->rows(); ++i) solid_fraction_->append(nan_grid.data());
}

}  // namespace mushy::results::internal
