#include "grainlab/version.hpp"

namespace grainlab {
// Set by framework/CMakeLists.txt from `git rev-parse --short HEAD` at configure time.
const char* git_revision() { return GRAINLAB_GIT_REV; }
}  // namespace grainlab
