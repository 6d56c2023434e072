// `jb types`: the types the runtime knows (name, kind, where from), or their interfaces
// exported as .fbt/.dtp files for the 4diac IDE.
#pragma once

#include "run_args.hpp"

namespace jb::cli {

int export_types(const RunArgs& a);
int list_types(const RunArgs& a);

}  // namespace jb::cli
