#include "grainlab/version.hpp"

namespace grainlab {
// The revision of the source tree at the last build (framework/cmake/GitRevision.cmake).
const char* git_revision() {
  return
#include "git_revision.inc"
      ;
}
}  // namespace grainlab
