// An independent whole-file reader for the tests (plain HDF5 C API, no code shared with
// mushy_results): every group, dataset (type, shape, values) and attribute of a file as text,
// keyed by path, so two files can be compared entry by entry.
#pragma once

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mushy::results::testing {

// "/metrics/alignment" -> "dataset float8 [7]: 0.59999999999999998 ...", "/@status" ->
// "attribute string []: completed", "/frames/" -> "group".
using H5Dump = std::map<std::string, std::string>;

namespace dump_detail {

inline std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The values of a dataset or attribute of `n` elements of file type `type`, read by `read`.
template <typename Read>
std::string values(hid_t type, size_t n, Read read) {
  std::string out;
  const H5T_class_t c = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  out += c == H5T_STRING ? "string" : c == H5T_FLOAT ? "float" : c == H5T_INTEGER ? "int" : "?";
  if (c == H5T_INTEGER) out += H5Tget_sign(type) == H5T_SGN_NONE ? "u" : "s";
  if (c != H5T_STRING) out += std::to_string(size);
  out += ":";
  if (n == 0) return out;
  if (c == H5T_STRING) {
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5T_CSET_UTF8);
    std::vector<char*> p(n, nullptr);
    if (read(mem, p.data()) < 0) throw std::runtime_error("cannot read strings");
    for (char* s : p) {
      out += " \"" + std::string(s != nullptr ? s : "") + "\"";
      H5free_memory(s);
    }
    H5Tclose(mem);
  } else if (c == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_NONE) {
    std::vector<unsigned long long> v(n);
    if (read(H5T_NATIVE_ULLONG, v.data()) < 0) throw std::runtime_error("cannot read uints");
    for (auto x : v) out += " " + std::to_string(x);
  } else if (c == H5T_INTEGER) {
    std::vector<long long> v(n);
    if (read(H5T_NATIVE_LLONG, v.data()) < 0) throw std::runtime_error("cannot read ints");
    for (auto x : v) out += " " + std::to_string(x);
  } else if (c == H5T_FLOAT) {
    std::vector<double> v(n);
    if (read(H5T_NATIVE_DOUBLE, v.data()) < 0) throw std::runtime_error("cannot read floats");
    for (double x : v) out += " " + number(x);
  } else {
    throw std::runtime_error("unexpected HDF5 type class");
  }
  return out;
}

inline std::string shape(hid_t space, size_t* n) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::string s = "[";
  *n = 1;
  for (size_t i = 0; i < dims.size(); ++i) {
    s += (i ? " " : "") + std::to_string(dims[i]);
    *n *= dims[i];
  }
  return s + "]";
}

inline herr_t attribute(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto& [dump, path] = *static_cast<std::pair<H5Dump*, std::string>*>(data);
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  hid_t sp = H5Aget_space(a);
  size_t n = 0;
  const std::string sh = shape(sp, &n);
  (*dump)[path + "@" + name] = "attribute " + sh + " " + values(t, n, [a](hid_t mem, void* buf) {
                                 return H5Aread(a, mem, buf);
                               });
  H5Sclose(sp);
  H5Tclose(t);
  H5Aclose(a);
  return 0;
}

inline void attributes(hid_t obj, const std::string& path, H5Dump& dump) {
  std::pair<H5Dump*, std::string> data{&dump, path};
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, attribute, &data);
}

inline void walk(hid_t file, const std::string& path, H5Dump& dump) {
  hid_t obj = H5Oopen(file, path.c_str(), H5P_DEFAULT);
  if (obj < 0) throw std::runtime_error("cannot open " + path);
  const std::string base = path == "/" ? "" : path;
  if (H5Iget_type(obj) == H5I_GROUP) {
    dump[base + "/"] = "group";
    attributes(obj, base + "/", dump);
    H5G_info_t info;
    H5Gget_info(obj, &info);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t len =
          H5Lget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      std::string name(static_cast<size_t>(len), '\0');
      H5Lget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                         H5P_DEFAULT);
      walk(file, base + "/" + name, dump);
    }
  } else {
    hid_t t = H5Dget_type(obj);
    hid_t sp = H5Dget_space(obj);
    size_t n = 0;
    const std::string sh = shape(sp, &n);
    dump[path] = "dataset " + sh + " " + values(t, n, [obj](hid_t mem, void* buf) {
                   return H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
                 });
    attributes(obj, path, dump);
    H5Sclose(sp);
    H5Tclose(t);
  }
  H5Oclose(obj);
}

}  // namespace dump_detail

inline H5Dump dump_file(const std::string& h5) {
  hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + h5);
  H5Dump d;
  try {
    dump_detail::walk(f, "/", d);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return d;
}

}  // namespace mushy::results::testing
