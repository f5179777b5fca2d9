// results.h5's identity: its run id, so a resume never merges two runs' rows into one file.
#include <cstdio>
#include <random>

#include "grainlab/errors.hpp"
#include "grainlab/params.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {

std::string new_run_id() {
  std::random_device rd;
  std::string s;
  char buf[9];
  for (int k = 0; k < 4; ++k) {
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(rd()));
    s += buf;
  }
  return s;
}

ResultsIdentity read_results_identity(const std::string& file) {
  h5::QuietErrors quiet;
  ResultsIdentity id;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw InputError(file + ": cannot be opened as HDF5, so it cannot be told whose results it holds; "
                            "move it away or resume into a new --out");
  h5::Handle file_handle(f);
  if (!h5::exists(f, "/meta")) return id;
  h5::Handle meta = h5::require_group(f, "/meta");
  if (h5::has_attr(meta.get(), "run_id")) id.run_id = h5::read_attr_string(meta.get(), "run_id");
  if (h5::has_attr(meta.get(), "config_json")) {
    try {
      id.experiment = json::parse(h5::read_attr_string(meta.get(), "config_json")).value("experiment", "");
    } catch (const json::exception&) {
    }
  }
  return id;
}

}  // namespace grainlab
