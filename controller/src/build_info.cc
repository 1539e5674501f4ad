#include "forager/build_info.h"

#include "forager_build_info_values.h"  // generated: build/generated/

namespace forager {

const char* BuildGitCommit() { return FORAGER_GIT_COMMIT; }
const char* BuildGitDirty() { return FORAGER_GIT_DIRTY; }

}  // namespace forager
