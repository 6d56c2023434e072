// What every jb command exits with (the README's "Exit codes"): one list, so that a caller (a
// script, `jb deploy` reading its devices, CI) reads the same number the same way everywhere.
#pragma once

namespace jb {

enum ExitCode : int {
  kExitOk = 0,
  kExitTestsFailed = 1,   ///< a test failed (TEST_CONDITION; a `jb test` sequence)
  kExitBadInput = 2,      ///< a file, option or parameter refused before anything ran
  kExitPeersMissing = 3,  ///< a device's peers did not all come within --wait
  kExitStartFailed = 4,   ///< the system did not start: a block's INIT failed, a device did not
  kExitPeerFailed = 5,    ///< a device failed during the run (the arm was held, then the run ended)
};

}  // namespace jb
