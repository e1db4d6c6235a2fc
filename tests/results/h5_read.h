// Independent readers for the tests: plain HDF5 C API, no code shared with mushy_results.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mushy::results::testing {

// Opens a file read-only and closes it at scope end.
class H5File {
 public:
  explicit H5File(const std::string& path)
      : id_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
    if (id_ < 0) throw std::runtime_error("cannot open " + path);
  }
  ~H5File() { H5Fclose(id_); }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

inline bool link_exists(hid_t file, const std::string& path) {
  // Walks the path so a missing parent answers false instead of failing.
  size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    if (H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

inline std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("no dataset " + path);
  hid_t sp = H5Dget_space(ds);
  std::vector<hsize_t> dims(static_cast<size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return dims;
}

inline std::vector<double> read_all(hid_t file, const std::string& path) {
  size_t n = 1;
  for (hsize_t d : dims_of(file, path)) n *= d;
  std::vector<double> v(n);
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (n > 0) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  return v;
}

inline H5T_class_t type_class(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t t = H5Dget_type(ds);
  const H5T_class_t c = H5Tget_class(t);
  H5Tclose(t);
  H5Dclose(ds);
  return c;
}

// Variable-length string attribute of an object (path "/" for the root).
inline std::string string_attr(hid_t file, const std::string& object, const std::string& name) {
  hid_t a = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("no attribute " + object + "@" + name);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* s = nullptr;
  H5Aread(a, t, &s);
  std::string out = s != nullptr ? s : "";
  H5free_memory(s);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

inline double number_attr(hid_t file, const std::string& object, const std::string& name) {
  hid_t a = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("no attribute " + object + "@" + name);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}

inline std::vector<std::string> strings(hid_t file, const std::string& path) {
  size_t n = 1;
  const auto dims = dims_of(file, path);
  for (hsize_t d : dims) n *= d;
  std::vector<char*> ptrs(n, nullptr);
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  // HDF5 converts no string between character sets: read in the one it was written in.
  const hid_t stored = H5Dget_type(ds);
  H5Tset_cset(t, H5Tget_cset(stored));
  H5Tclose(stored);
  if (n > 0) H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
  std::vector<std::string> out;
  for (char* p : ptrs) {
    out.emplace_back(p != nullptr ? p : "");
    H5free_memory(p);
  }
  H5Tclose(t);
  H5Dclose(ds);
  return out;
}

// Bit for bit, NaN (a value not computed) matching NaN: two runs that must agree exactly.
inline bool same_values(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i])))) return false;
  return true;
}

// max_i |x_i − y_i| over two series of one size (infinity when the sizes differ).
inline double max_abs_difference(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - y[i]));
  return d;
}

}  // namespace mushy::results::testing
