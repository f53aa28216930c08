#include "core/version.h"

namespace octoarm {

const char* Version() { return OCTOARM_VERSION; }

}  // namespace octoarm
