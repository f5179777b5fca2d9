#include "hdf5_util.hpp"

#include <numeric>

#include "grainlab/errors.hpp"

namespace grainlab::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: H5Idec_ref(id_); break;
  }
  id_ = H5I_INVALID_HID;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

namespace {

// The innermost few descriptions of the current HDF5 error stack: the innermost usually
// names the real cause (errno text, "name doesn't exist", ...).
// The system's reason when a read or write of the file failed ("File too large", "No
// space left on device"): HDF5 puts it in the innermost description as error message = '...'.
std::string system_cause(const std::string& desc) {
  const std::string key = "error message = '";
  const auto a = desc.find(key);
  if (a == std::string::npos || desc.find("errno = ") == std::string::npos) return "";
  const auto b = desc.find('\'', a + key.size());
  return desc.substr(a + key.size(), b == std::string::npos ? std::string::npos : b - a - key.size());
}

std::string stack_message(std::string* cause = nullptr) {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        auto& v = *static_cast<std::vector<std::string>*>(out);
        if (e->desc && v.size() < 3) v.emplace_back(e->desc);
        return 0;
      },
      &descs);
  H5Eclear2(H5E_DEFAULT);
  if (cause)
    for (auto& d : descs)
      if (cause->empty()) *cause = system_cause(d);
  std::string s;
  for (auto& d : descs) s += (s.empty() ? "" : "; ") + d;
  return s.empty() ? "unknown HDF5 error" : s;
}

}  // namespace

// A failed write of the file itself (full disk, quota, size limit) is an OutputError with
// the system's reason; any other HDF5 failure a RunError with HDF5's.
[[noreturn]] void fail(const std::string& what) {
  std::string cause;
  const std::string m = stack_message(&cause);
  if (!cause.empty()) throw OutputError("results.h5: " + what + ": " + cause);
  throw RunError("results.h5: " + what + ": " + m);
}

hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}

std::vector<std::string> split_path(const std::string& p) {
  if (p.empty() || p[0] != '/')
    throw RunError("results.h5: path '" + p + "' must be absolute (start with '/')");
  std::vector<std::string> parts;
  std::size_t start = 1;
  while (start <= p.size()) {
    auto end = p.find('/', start);
    if (end == std::string::npos) end = p.size();
    if (end == start)
      throw RunError("results.h5: path '" + p + "' has an empty component");
    parts.push_back(p.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool exists(hid_t file, const std::string& abs_path) {
  if (abs_path == "/") return true;
  std::string prefix;
  for (auto& part : split_path(abs_path)) {
    prefix += "/" + part;
    htri_t e = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
    if (e <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    // A link may exist while its target does not (dangling soft link).
    if (H5Oexists_by_name(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

namespace {

// The kind of object at a path (basic info only: cheap, and the same call across 1.10/1.12).
H5O_type_t object_type(hid_t file, const std::string& path) {
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  check(H5Oget_info_by_name3(file, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT),
        "inspect " + path);
#else
  H5O_info_t info;
  check(H5Oget_info_by_name2(file, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT),
        "inspect " + path);
#endif
  return info.type;
}

}  // namespace

Handle require_group(hid_t file, const std::string& abs_path) {
  if (abs_path == "/") return Handle(check_id(H5Gopen2(file, "/", H5P_DEFAULT), "open /"));
  if (exists(file, abs_path)) {
    if (object_type(file, abs_path) != H5O_TYPE_GROUP)
      throw RunError("results.h5: " + abs_path + " exists and is not a group");
    return Handle(check_id(H5Gopen2(file, abs_path.c_str(), H5P_DEFAULT), "open " + abs_path));
  }
  split_path(abs_path);  // validates
  Handle lcpl(check_id(H5Pcreate(H5P_LINK_CREATE), "link property list"));
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "intermediate groups");
  check(H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), "link encoding");
  return Handle(check_id(H5Gcreate2(file, abs_path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                         "create group " + abs_path));
}

Handle require_object(hid_t file, const std::string& abs_path) {
  if (abs_path != "/" && exists(file, abs_path))
    return Handle(check_id(H5Oopen(file, abs_path.c_str(), H5P_DEFAULT), "open " + abs_path));
  return require_group(file, abs_path);
}

namespace {

Handle fresh_attr(hid_t obj, const std::string& key, hid_t type, hid_t space) {
  if (H5Aexists(obj, key.c_str()) > 0)
    check(H5Adelete(obj, key.c_str()), "replace attribute " + key);
  H5Eclear2(H5E_DEFAULT);
  return Handle(check_id(H5Acreate2(obj, key.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                         "create attribute " + key));
}

Handle utf8_string_type() {
  Handle t(check_id(H5Tcopy(H5T_C_S1), "string type"));
  check(H5Tset_size(t.get(), H5T_VARIABLE), "string size");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string encoding");
  return t;
}

}  // namespace

void write_attr(hid_t obj, const std::string& key, const std::string& value) {
  Handle type = utf8_string_type();
  Handle space(check_id(H5Screate(H5S_SCALAR), "scalar space"));
  Handle a = fresh_attr(obj, key, type.get(), space.get());
  const char* p = value.c_str();
  check(H5Awrite(a.get(), type.get(), &p), "write attribute " + key);
}

void write_attr(hid_t obj, const std::string& key, double value) {
  Handle space(check_id(H5Screate(H5S_SCALAR), "scalar space"));
  Handle a = fresh_attr(obj, key, H5T_IEEE_F64LE, space.get());
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), "write attribute " + key);
}

void write_attr(hid_t obj, const std::string& key, std::int64_t value) {
  Handle space(check_id(H5Screate(H5S_SCALAR), "scalar space"));
  Handle a = fresh_attr(obj, key, H5T_STD_I64LE, space.get());
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), "write attribute " + key);
}

bool has_attr(hid_t obj, const std::string& key) {
  htri_t e = H5Aexists(obj, key.c_str());
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

std::string read_attr_string(hid_t obj, const std::string& key) {
  Handle a(check_id(H5Aopen(obj, key.c_str(), H5P_DEFAULT), "open attribute " + key));
  Handle ftype(check_id(H5Aget_type(a.get()), "attribute type " + key));
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    throw RunError("results.h5: attribute " + key + " is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle type = utf8_string_type();
    char* p = nullptr;
    check(H5Aread(a.get(), type.get(), &p), "read attribute " + key);
    std::string s = p ? p : "";
    Handle space(check_id(H5Aget_space(a.get()), "attribute space"));
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, &p);
    return s;
  }
  std::size_t n = H5Tget_size(ftype.get());
  std::string s(n, '\0');
  check(H5Aread(a.get(), ftype.get(), s.data()), "read attribute " + key);
  return s.substr(0, s.find('\0'));
}

double read_attr_double(hid_t obj, const std::string& key) {
  Handle a(check_id(H5Aopen(obj, key.c_str(), H5P_DEFAULT), "open attribute " + key));
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + key);
  return v;
}

namespace {

hid_t file_type_of(hid_t mem_type) {
  if (H5Tequal(mem_type, H5T_NATIVE_DOUBLE) > 0) return H5T_IEEE_F64LE;
  if (H5Tequal(mem_type, H5T_NATIVE_INT64) > 0) return H5T_STD_I64LE;
  throw RunError("results.h5: unsupported dataset type");
}

}  // namespace

void write_dataset(hid_t file, const std::string& abs_path, hid_t mem_type, const void* data,
                   const std::vector<std::size_t>& shape) {
  auto parts = split_path(abs_path);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(dims.empty()
                   ? check_id(H5Screate(H5S_SCALAR), "scalar space")
                   : check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                              "dataspace for " + abs_path));
  const hid_t ftype = file_type_of(mem_type);
  if (exists(file, abs_path)) {
    if (object_type(file, abs_path) != H5O_TYPE_DATASET)
      throw RunError("results.h5: " + abs_path + " exists and is not a dataset");
    Handle d(check_id(H5Dopen2(file, abs_path.c_str(), H5P_DEFAULT), "open " + abs_path));
    Handle old_type(check_id(H5Dget_type(d.get()), "type of " + abs_path));
    Handle old_space(check_id(H5Dget_space(d.get()), "space of " + abs_path));
    // Same type and shape: overwrite in place, so a histogram rewritten each interval does
    // not grow the file.
    if (H5Tequal(old_type.get(), ftype) > 0 && H5Sextent_equal(old_space.get(), space.get()) > 0) {
      check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + abs_path);
      return;
    }
    d.reset();
    check(H5Ldelete(file, abs_path.c_str(), H5P_DEFAULT), "replace " + abs_path);
  }
  std::string parent;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) parent += "/" + parts[k];
  if (!parent.empty()) require_group(file, parent);
  Handle d(check_id(H5Dcreate2(file, abs_path.c_str(), ftype, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset " + abs_path));
  std::size_t count = std::accumulate(shape.begin(), shape.end(), std::size_t{1},
                                      std::multiplies<>());
  if (count > 0)
    check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + abs_path);
}

std::vector<hsize_t> dataset_dims(hid_t file, const std::string& abs_path) {
  Handle d(check_id(H5Dopen2(file, abs_path.c_str(), H5P_DEFAULT), "open " + abs_path));
  Handle space(check_id(H5Dget_space(d.get()), "space of " + abs_path));
  int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

}  // namespace grainlab::h5
