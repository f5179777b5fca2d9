#pragma once
// Versions checked across the plugin boundary. Bump kAbiVersion whenever a type that
// crosses into a plugin (anything in framework/include/grainlab) changes layout.
namespace grainlab {
inline constexpr int kAbiVersion = 6;
inline constexpr const char* kVersion = "0.1.0";
const char* git_revision();  // filled at configure time
}  // namespace grainlab
