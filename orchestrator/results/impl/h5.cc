#include "orchestrator/results/impl/h5.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mushy::results::internal {
namespace {

// The innermost message of the current HDF5 error stack, so exceptions carry the cause.
herr_t collect_error(unsigned n, const H5E_error2_t* err, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (n == 0 && err->desc != nullptr) *out = err->desc;
  return 0;
}

[[noreturn]] void fail(const std::string& what) {
  std::string cause;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &cause);
  throw std::runtime_error("HDF5: " + what + (cause.empty() ? "" : " (" + cause + ")"));
}

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(t.get(), H5T_VARIABLE), "set string size");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "set string charset");
  return t;
}

Handle scalar_space() {
  return Handle(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
}

Handle simple_space(const std::vector<hsize_t>& dims) {
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                "create dataspace");
}

hsize_t product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
}

// Replaces an attribute of the given type with a scalar value.
void write_scalar_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "delete " + name);
  Handle space = scalar_space();
  Handle attr(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "create attribute " + name);
  check(H5Awrite(attr.get(), mem_type, value), "write attribute " + name);
}

// Reads n strings (variable or fixed length) from a dataset or attribute.
template <typename Reader>
std::vector<std::string> read_string_items(hid_t file_type, hsize_t n, Reader read,
                                           const std::string& what) {
  std::vector<std::string> out;
  if (H5Tget_class(file_type) != H5T_STRING) {
    throw std::runtime_error("HDF5: " + what + " is not a string");
  }
  if (H5Tis_variable_str(file_type) > 0) {
    Handle mem = string_type();
    std::vector<char*> ptrs(n, nullptr);
    check(read(mem.get(), ptrs.data()), "read " + what);
    for (char* p : ptrs) {
      out.emplace_back(p != nullptr ? p : "");
      H5free_memory(p);
    }
  } else {
    const size_t size = H5Tget_size(file_type);
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
    check(H5Tset_size(mem.get(), size), "set string size");
    std::vector<char> buf(size * n);
    check(read(mem.get(), buf.data()), "read " + what);
    for (hsize_t i = 0; i < n; ++i) {
      const char* s = buf.data() + i * size;
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

}  // namespace

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id < 0) fail(what);
}

Handle::~Handle() {
  reset();
}

Handle::Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) {
  other.id_ = H5I_INVALID_HID;
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() noexcept {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = H5I_INVALID_HID;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}

Handle create_file(const std::filesystem::path& path) {
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "create " + path.string());
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(hid_t file)>& fill) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    const Handle file = create_file(tmp);
    fill(file.get());
  }
  std::filesystem::rename(tmp, path);
}

Handle open_file_readonly(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("results file " + path.string() + " does not exist");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw std::runtime_error(path.string() + " is not an HDF5 file (so not a mushy results file)");
  }
  // A damaged file (a run killed while creating it) is reported by our message alone, not by
  // HDF5's diagnostic stack on stderr as well.
  hid_t id = -1;
  H5E_BEGIN_TRY {
    id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  H5E_END_TRY;
  if (id < 0)
    throw std::runtime_error(path.string() +
                             " cannot be opened: it is truncated or damaged (a run killed while "
                             "it was being written leaves it so)");
  return Handle(id, H5Fclose, "open " + path.string());
}

Handle open_file_readwrite(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("results file " + path.string() + " does not exist");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw std::runtime_error(path.string() + " is not an HDF5 file (so not a mushy results file)");
  }
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                "open " + path.string() + " for writing");
}

Handle create_group(hid_t loc, const std::string& name) {
  return Handle(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group " + name);
}

Handle open_group(hid_t loc, const std::string& name) {
  return Handle(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose, "open group " + name);
}

Handle open_dataset(hid_t loc, const std::string& name) {
  return Handle(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists fails (rather than answering false) when an intermediate group is missing.
  std::string prefix;
  size_t start = path.starts_with('/') ? 1 : 0;
  if (start == 1) prefix = "/";
  while (start <= path.size()) {
    const size_t end = std::min(path.find('/', start), path.size());
    if (end == start) break;
    prefix += path.substr(start, end - start);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    prefix += '/';
    start = end + 1;
  }
  return true;
}

std::vector<std::string> link_names(hid_t loc, const std::string& group) {
  Handle g = open_group(loc, group);
  H5G_info_t info;
  check(H5Gget_info(g.get(), &info), "list " + group);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("name in " + group);
    std::string name(static_cast<size_t>(len), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void delete_link(hid_t loc, const std::string& name) {
  check(H5Ldelete(loc, name.c_str(), H5P_DEFAULT), "delete " + name);
}

void flush(hid_t file) {
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
}

void write_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type = string_type();
  const char* p = value.c_str();
  write_scalar_attribute(obj, name, type.get(), type.get(), &p);
}

void write_attribute(hid_t obj, const std::string& name, double value) {
  write_scalar_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void write_attribute(hid_t obj, const std::string& name, uint64_t value) {
  write_scalar_attribute(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

void write_attribute(hid_t obj, const std::string& name, uint32_t value) {
  write_scalar_attribute(obj, name, H5T_STD_U32LE, H5T_NATIVE_UINT32, &value);
}

void write_attribute(hid_t obj, const std::string& name, bool value) {
  const uint8_t v = value ? 1 : 0;
  write_scalar_attribute(obj, name, H5T_STD_U8LE, H5T_NATIVE_UINT8, &v);
}

bool has_attribute(hid_t obj, const std::string& name) {
  return H5Aexists(obj, name.c_str()) > 0;
}

std::string read_string_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "type of attribute " + name);
  auto items = read_string_items(
      type.get(), 1, [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); },
      "attribute " + name);
  return items.front();
}

double read_double_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  double v = std::numeric_limits<double>::quiet_NaN();
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

uint64_t read_uint64_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  uint64_t v = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_UINT64, &v), "read attribute " + name);
  return v;
}

void write_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = string_type();
  Handle space = scalar_space();
  Handle ds(
      H5Dcreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, "create dataset " + name);
  const char* p = value.c_str();
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "write " + name);
}

void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  Handle type = string_type();
  Handle space = simple_space({values.size()});
  Handle ds(
      H5Dcreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, "create dataset " + name);
  if (values.empty()) return;
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
        "write " + name);
}

namespace {

// A dataset of `dims` in the file type, filled from memory of the matching native type.
void write_typed(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                 hid_t file_type, hid_t memory_type, const void* data) {
  Handle space = simple_space(dims);
  Handle ds(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, "create dataset " + name);
  if (product(dims) == 0) return;
  check(H5Dwrite(ds.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
}

}  // namespace

void write_doubles(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const double* data) {
  write_typed(loc, name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data);
}

void write_uint32(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                  const uint32_t* data) {
  write_typed(loc, name, dims, H5T_STD_U32LE, H5T_NATIVE_UINT32, data);
}

void write_uint8(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                 const uint8_t* data) {
  write_typed(loc, name, dims, H5T_STD_U8LE, H5T_NATIVE_UINT8, data);
}

std::string read_string(hid_t loc, const std::string& name) {
  Handle ds = open_dataset(loc, name);
  Handle type(H5Dget_type(ds.get()), H5Tclose, "type of " + name);
  auto items = read_string_items(
      type.get(), 1,
      [&](hid_t mem, void* buf) {
        return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      },
      name);
  return items.front();
}

std::vector<std::string> read_strings(hid_t loc, const std::string& name) {
  const auto dims = dataset_dims(loc, name);
  const hsize_t n = product(dims);
  if (n == 0) return {};
  Handle ds = open_dataset(loc, name);
  Handle type(H5Dget_type(ds.get()), H5Tclose, "type of " + name);
  return read_string_items(
      type.get(), n,
      [&](hid_t mem, void* buf) {
        return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      },
      name);
}

std::vector<hsize_t> dataset_dims(hid_t loc, const std::string& name) {
  Handle ds = open_dataset(loc, name);
  Handle space(H5Dget_space(ds.get()), H5Sclose, "space of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("rank of " + name);
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name, std::vector<hsize_t>* dims) {
  const auto shape = dataset_dims(loc, name);
  if (dims != nullptr) *dims = shape;
  std::vector<double> out(product(shape));
  if (out.empty()) return out;
  Handle ds = open_dataset(loc, name);
  check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
        "read " + name);
  return out;
}

AppendableDataset::AppendableDataset(hid_t loc, const std::string& name,
                                     std::vector<hsize_t> row_shape, hid_t file_type,
                                     hid_t mem_type, hsize_t chunk_rows)
    : row_shape_(std::move(row_shape)), mem_type_(mem_type), name_(name) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t d : row_shape_) {
    if (d == 0) throw std::invalid_argument("HDF5: row of " + name + " has a zero dimension");
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               H5Sclose, "create space of " + name);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties");
  check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk " + name);
  if (H5Tget_class(file_type) == H5T_FLOAT) {
    // Rows that were extended but never written (a crash mid-append) read as NaN, not 0.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    check(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &nan), "fill value " + name);
  }
  dataset_ = Handle(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, "create dataset " + name);
}

AppendableDataset AppendableDataset::open(hid_t loc, const std::string& name, hid_t mem_type) {
  AppendableDataset d;
  d.dataset_ = open_dataset(loc, name);
  d.mem_type_ = mem_type;
  d.name_ = name;
  const auto dims = dataset_dims(loc, name);
  if (dims.empty()) throw std::runtime_error("HDF5: " + name + " is not an extensible dataset");
  d.rows_ = dims[0];
  d.row_shape_.assign(dims.begin() + 1, dims.end());
  return d;
}

void AppendableDataset::truncate(hsize_t rows) {
  if (rows >= rows_) return;
  std::vector<hsize_t> dims{rows};
  dims.insert(dims.end(), row_shape_.begin(), row_shape_.end());
  check(H5Dset_extent(dataset_.get(), dims.data()), "shrink " + name_);
  rows_ = rows;
}

hsize_t AppendableDataset::row_size() const {
  return product(row_shape_);
}

void AppendableDataset::append(const void* row) {
  std::vector<hsize_t> dims{rows_ + 1}, start{rows_}, count{1};
  for (hsize_t d : row_shape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(dataset_.get(), dims.data()), "extend " + name_);
  Handle file_space(H5Dget_space(dataset_.get()), H5Sclose, "space of " + name_);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "select row of " + name_);
  Handle mem_space = simple_space(count);
  check(H5Dwrite(dataset_.get(), mem_type_, mem_space.get(), file_space.get(), H5P_DEFAULT, row),
        "append to " + name_);
  ++rows_;
}

}  // namespace mushy::results::internal
