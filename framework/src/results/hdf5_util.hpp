#pragma once
// Small helpers over the HDF5 C API for the results writer: owned identifiers, error
// checks that carry HDF5's own message, absolute-path groups, attributes, datasets.
// Private to framework/src/results (hdf5.h never reaches a public header).
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace grainlab::h5 {

// Owns one HDF5 identifier of any kind and closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Turns off HDF5's automatic stack printing while alive: failures become exceptions
// carrying the same text instead of a wall of stderr.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Throw RunError("results.h5: <what>: <HDF5 message>") when an HDF5 call failed.
hid_t check_id(hid_t id, const std::string& what);
void check(herr_t status, const std::string& what);

// "/a/b/c" -> {"a","b","c"}; throws on a relative path or an empty component.
std::vector<std::string> split_path(const std::string& abs_path);
// True when every component of the absolute path exists (links and objects).
bool exists(hid_t file, const std::string& abs_path);
// Opens the group at the absolute path, creating it and any missing parents.
Handle require_group(hid_t file, const std::string& abs_path);
// Opens the group or dataset at the path; creates a group there when nothing exists.
Handle require_object(hid_t file, const std::string& abs_path);

// Attributes (replaced when present). Strings are variable-length UTF-8 (h5py: str).
void write_attr(hid_t obj, const std::string& key, const std::string& value);
void write_attr(hid_t obj, const std::string& key, double value);
void write_attr(hid_t obj, const std::string& key, std::int64_t value);
bool has_attr(hid_t obj, const std::string& key);
std::string read_attr_string(hid_t obj, const std::string& key);
double read_attr_double(hid_t obj, const std::string& key);

// Writes a dataset of a native type (H5T_NATIVE_DOUBLE, H5T_NATIVE_INT64) with a row-major
// shape ({} = scalar) at an absolute path, creating parents. An existing dataset of the same
// type and shape is overwritten in place (attributes kept); another one is replaced.
void write_dataset(hid_t file, const std::string& abs_path, hid_t mem_type, const void* data,
                   const std::vector<std::size_t>& shape);
// Dimensions of the dataset at the path.
std::vector<hsize_t> dataset_dims(hid_t file, const std::string& abs_path);

}  // namespace grainlab::h5
