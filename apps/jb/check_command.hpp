// `jb check`: a system validated without running it: what each device would carry to the
// others, the applications no Mapping places checked as a deployment would.
#pragma once

#include "run_args.hpp"

namespace jb::cli {

int check(const RunArgs& a);

}  // namespace jb::cli
