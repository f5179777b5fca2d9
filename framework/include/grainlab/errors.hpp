#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace grainlab {
// Bad input (exit code 2): every message names a JSON pointer or a file and the fix.
struct InputError : std::runtime_error {
  std::vector<std::string> messages;
  explicit InputError(const std::string& m) : std::runtime_error(m), messages{m} {}
  explicit InputError(std::vector<std::string> ms)
      : std::runtime_error(join(ms)), messages(std::move(ms)) {}
  static std::string join(const std::vector<std::string>& ms) {
    std::string s;
    for (auto& m : ms) s += (s.empty() ? "" : "\n") + m;
    return s;
  }
};
// A run that went wrong numerically or at run time (exit code 1), with a diagnostic.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Results or a checkpoint could not be written (disk full, quota, file size limit: exit
// code 3): what was written before stays readable; free space and resume.
struct OutputError : RunError {
  using RunError::RunError;
};
// A plugin that cannot be loaded (missing symbol, ABI mismatch, duplicate, unknown name).
struct PluginError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace grainlab
