// Reads the end of a results.h5 for the sweep summary: no writer helpers, plain C API.
#include "results_peek.hpp"

#include <hdf5.h>

#include <filesystem>
#include <vector>

namespace grainlab::cli {
namespace {

herr_t max_step(hid_t group, const char* name, const H5L_info_t*, void* out) {
  hid_t g = H5Gopen2(group, name, H5P_DEFAULT);
  if (g < 0) return 0;
  if (H5Aexists(g, "step") > 0) {
    hid_t a = H5Aopen(g, "step", H5P_DEFAULT);
    long long step = 0;
    if (H5Aread(a, H5T_NATIVE_LLONG, &step) >= 0) {
      auto* best = static_cast<long long*>(out);
      if (step > *best) *best = step;
    }
    H5Aclose(a);
  }
  H5Gclose(g);
  return 0;
}

bool last_value(hid_t f, const std::string& path, double& out) {
  if (H5Lexists(f, "/series", H5P_DEFAULT) <= 0 || H5Lexists(f, "/series/macro", H5P_DEFAULT) <= 0 ||
      H5Lexists(f, path.c_str(), H5P_DEFAULT) <= 0)
    return false;
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d < 0) return false;
  hid_t s = H5Dget_space(d);
  hssize_t n = H5Sget_simple_extent_npoints(s);
  bool ok = false;
  if (n > 0) {
    hsize_t start = hsize_t(n - 1), count = 1;
    H5Sselect_hyperslab(s, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    hid_t m = H5Screate_simple(1, &count, nullptr);
    ok = H5Dread(d, H5T_NATIVE_DOUBLE, m, s, H5P_DEFAULT, &out) >= 0;
    H5Sclose(m);
  }
  H5Sclose(s);
  H5Dclose(d);
  return ok;
}

}  // namespace

json peek_results(const std::string& path) {
  if (!std::filesystem::exists(path)) return nullptr;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // a missing or broken file is a null, not noise
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return nullptr;
  json out = {{"steps", nullptr}, {"end", json::object()}};
  if (H5Lexists(f, "/snapshots", H5P_DEFAULT) > 0) {
    long long best = -1;
    hid_t g = H5Gopen2(f, "/snapshots", H5P_DEFAULT);
    H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, max_step, &best);
    H5Gclose(g);
    if (best >= 0) out["steps"] = best;
  }
  for (const char* col : {"axial_strain", "q", "u"}) {
    double v = 0;
    if (last_value(f, std::string("/series/macro/") + col, v)) out["end"][col] = v;
  }
  H5Fclose(f);
  return out;
}

}  // namespace grainlab::cli
