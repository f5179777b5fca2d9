#pragma once
// What the sweep summary reads from a variant's results.h5 (HDF5 C API, read-only).
#include <string>

#include <grainlab/params.hpp>

namespace grainlab::cli {

// {"steps": the largest step of /snapshots/*, "end": last row of /series/macro's
// axial_strain, q, u (those present)}; null when the file cannot be read.
json peek_results(const std::string& path);

}  // namespace grainlab::cli
