#pragma once
// The current time as UTC ISO 8601 text (2026-12-20T12:00:00Z): results' metadata, sweep
// manifests and statuses.
#include <ctime>
#include <string>

namespace grainlab {

inline std::string utc_time_text() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace grainlab
