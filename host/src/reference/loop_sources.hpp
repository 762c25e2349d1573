// The C sources `obsctl simulate` compiles at run time: common/obsctl_real.h,
// common/loop/* and the driver (driver/obsctl_ref_driver.c), embedded in the binary at
// build time (embed_sources.cmake) so the tool does not depend on the source tree.
#pragma once

#include <vector>

namespace obsctl::reference {

struct SourceFile {
  const char* path;  // relative to the build folder: "obsctl_real.h", "loop/obsctl_loop.c"
  const char* text;
};

const std::vector<SourceFile>& loopSources();

}  // namespace obsctl::reference
