#include "jointblocks/common/data_dir.hpp"

#include <cstdlib>

#if !defined(JB_SOURCE_DIR) || !defined(JB_INSTALL_DATADIR)
#error "JB_SOURCE_DIR and JB_INSTALL_DATADIR must be defined by the build"
#endif

namespace jb {

std::filesystem::path data_dir(std::string_view what) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("JB_DATA_DIR"); env != nullptr && *env != '\0')
    return fs::path(env) / what;
  // In the source tree the types live beside their C++ blocks.
  const fs::path source = what == "types" ? fs::path(JB_SOURCE_DIR) / "blocks" / "joint" / "types"
                                          : fs::path(JB_SOURCE_DIR) / what;
  std::error_code ec;
  if (fs::is_directory(source, ec)) return source;
  return fs::path(JB_INSTALL_DATADIR) / what;
}

}  // namespace jb
