#pragma once
// Where sinks write. The run's implementation writes results.h5 (see docs/results.md);
// tests may use an in-memory one.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace grainlab {

class Recorder {
 public:
  virtual ~Recorder() = default;
  // Appends one row to the time series /series/<group>; every row of a group has the same
  // columns in the same order.
  virtual void row(const std::string& group,
                   const std::vector<std::pair<std::string, double>>& values) = 0;
  // Writes (or replaces) a dataset at an absolute path, e.g. /histograms/peak/normals,
  // with a row-major shape.
  virtual void array(const std::string& path, std::span<const double> data,
                     const std::vector<std::size_t>& shape) = 0;
  virtual void array_int(const std::string& path, std::span<const std::int64_t> data,
                         const std::vector<std::size_t>& shape) = 0;
  // A string attribute on a group or dataset (created as a group if absent).
  virtual void attribute(const std::string& path, const std::string& key,
                         const std::string& value) = 0;
  virtual void attribute(const std::string& path, const std::string& key, double value) = 0;
  // Makes everything written so far durable (a killed run stays readable).
  virtual void flush() = 0;
};

}  // namespace grainlab
