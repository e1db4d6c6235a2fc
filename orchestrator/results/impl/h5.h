// Thin RAII and convenience layer over the HDF5 C API (1.10), private to mushy_results.
// Every failing call throws std::runtime_error naming what was being done and the HDF5 message.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mushy::results::internal {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  // Throws if id is negative (the call that produced it failed); `what` goes into the message.
  Handle(hid_t id, Closer close, const std::string& what);
  ~Handle();
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  void reset() noexcept;
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Throws if status is negative.
void check(herr_t status, const std::string& what);

Handle create_file(const std::filesystem::path& path);  // truncates
// Writes a whole file through `fill` into path.tmp, then renames it to path: a reader sees the
// old file or the new one, never half of one.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(hid_t file)>& fill);
Handle open_file_readonly(const std::filesystem::path& path);
// Throws std::runtime_error naming the file when it is missing or not an HDF5 file.
Handle open_file_readwrite(const std::filesystem::path& path);
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
Handle open_dataset(hid_t loc, const std::string& name);
// True if every component of the '/'-separated path exists below loc.
bool exists(hid_t loc, const std::string& path);
// The names of the links in a group, sorted.
std::vector<std::string> link_names(hid_t loc, const std::string& group);
// Unlinks an object (a group with everything below it, a dataset).
void delete_link(hid_t loc, const std::string& name);
void flush(hid_t file);

// Attributes (created or replaced). Strings are variable-length UTF-8.
void write_attribute(hid_t obj, const std::string& name, const std::string& value);
void write_attribute(hid_t obj, const std::string& name, double value);
void write_attribute(hid_t obj, const std::string& name, uint64_t value);
void write_attribute(hid_t obj, const std::string& name, uint32_t value);
void write_attribute(hid_t obj, const std::string& name, bool value);  // stored as uint8 0/1
bool has_attribute(hid_t obj, const std::string& name);
std::string read_string_attribute(hid_t obj, const std::string& name);
double read_double_attribute(hid_t obj, const std::string& name);    // any numeric type
uint64_t read_uint64_attribute(hid_t obj, const std::string& name);  // any integer type, exact

// Fixed datasets.
void write_string(hid_t loc, const std::string& name, const std::string& value);  // scalar
void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values);
void write_doubles(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const double* data);
void write_uint32(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                  const uint32_t* data);
void write_uint8(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                 const uint8_t* data);
std::string read_string(hid_t loc, const std::string& name);
std::vector<std::string> read_strings(hid_t loc, const std::string& name);
std::vector<hsize_t> dataset_dims(hid_t loc, const std::string& name);
// Any numeric dataset, converted to double; dims receives its shape when given.
std::vector<double> read_doubles(hid_t loc, const std::string& name,
                                 std::vector<hsize_t>* dims = nullptr);

// A dataset extensible along its first axis, written one row at a time.
class AppendableDataset {
 public:
  // row_shape: the shape of one row (may be empty for a 1D dataset of scalars). file_type and
  // mem_type: e.g. H5T_IEEE_F64LE / H5T_NATIVE_DOUBLE. Doubles are filled with NaN.
  AppendableDataset(hid_t loc, const std::string& name, std::vector<hsize_t> row_shape,
                    hid_t file_type, hid_t mem_type, hsize_t chunk_rows);
  // An existing extensible dataset (written by the constructor above, e.g. in an earlier
  // process): row shape and rows from its extent; appends continue after the last row.
  static AppendableDataset open(hid_t loc, const std::string& name, hid_t mem_type);
  // Shrinks the dataset to its first `rows` rows (no-op when it has no more).
  void truncate(hsize_t rows);
  // One row of prod(row_shape) elements of mem_type.
  void append(const void* row);
  hsize_t rows() const { return rows_; }
  hid_t id() const { return dataset_.get(); }
  hsize_t row_size() const;

 private:
  AppendableDataset() = default;
  Handle dataset_;
  std::vector<hsize_t> row_shape_;
  hid_t mem_type_ = H5I_INVALID_HID;
  hsize_t rows_ = 0;
  std::string name_;
};

}  // namespace mushy::results::internal
