#pragma once
// Independent readers for the results tests: plain HDF5 C API with default properties (what
// h5py or ParaView would do), so the tests do not trust the writer's own helpers.
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace rt {

struct File {
  hid_t id = -1;
  explicit File(const std::string& path) {
    id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw std::runtime_error("cannot open " + path);
  }
  ~File() {
    if (id >= 0) H5Fclose(id);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
};

inline bool exists(hid_t f, const std::string& path) {
  std::string prefix;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    auto end = path.find('/', pos);
    if (end == std::string::npos) end = path.size();
    prefix += "/" + path.substr(pos, end - pos);
    if (H5Lexists(f, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    pos = end + 1;
  }
  return true;
}

inline std::vector<hsize_t> dims(hid_t f, const std::string& path) {
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("no dataset " + path);
  hid_t s = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(s);
  std::vector<hsize_t> out(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(s, out.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return out;
}

template <class T>
std::vector<T> read(hid_t f, const std::string& path) {
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("no dataset " + path);
  hid_t s = H5Dget_space(d);
  std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  hid_t mt = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  if (!out.empty() && H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error("cannot read " + path);
  H5Sclose(s);
  H5Dclose(d);
  return out;
}

inline hid_t open_obj(hid_t f, const std::string& path) {
  hid_t o = H5Oopen(f, path.c_str(), H5P_DEFAULT);
  if (o < 0) throw std::runtime_error("no object " + path);
  return o;
}

inline std::string attr_string(hid_t f, const std::string& path, const std::string& key) {
  hid_t o = open_obj(f, path);
  hid_t a = H5Aopen(o, key.c_str(), H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("no attribute " + path + "@" + key);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  return s;
}

inline double attr_double(hid_t f, const std::string& path, const std::string& key) {
  hid_t o = open_obj(f, path);
  hid_t a = H5Aopen(o, key.c_str(), H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("no attribute " + path + "@" + key);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Oclose(o);
  return v;
}

// A fresh directory per test, removed afterwards.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("grainlab_results_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
  std::string h5() const { return (path / "results.h5").string(); }
};

}  // namespace rt
