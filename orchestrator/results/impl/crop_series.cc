#include "orchestrator/results/impl/crop_series.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "orchestrator/results/impl/metrics.h"

namespace mushy::results::internal {

CropSeries CropSeries::open(hid_t file) {
  CropSeries s;
  if (exists(file, "crop/rectangle")) {
    s.rectangle_ = AppendableDataset::open(file, "crop/rectangle", H5T_NATIVE_DOUBLE);
  }
  return s;
}

void CropSeries::check(const mushy::v1::DemReport& report) {
  if (!report.crop_rectangle().empty() && report.crop_rectangle_size() != 4) {
    throw std::invalid_argument("append_increment: DemReport.crop_rectangle has " +
                                std::to_string(report.crop_rectangle_size()) +
                                " values; expected x0, y0, x1, y1 or none");
  }
}

void CropSeries::append(hid_t file, const mushy::v1::DemReport& report) {
  if (!rectangle_) {
    Handle g = create_group(file, "crop");
    rectangle_.emplace(g.get(), "rectangle", std::vector<hsize_t>{4}, H5T_IEEE_F64LE,
                       H5T_NATIVE_DOUBLE, 64);
    write_attribute(rectangle_->id(), "unit", std::string("m"));
  }
  const double none[4] = {kNaN, kNaN, kNaN, kNaN};
  rectangle_->append(report.crop_rectangle().empty() ? none : report.crop_rectangle().data());
}

}  // namespace mushy::results::internal
