// The settings of a system's FORTE IP layer (the blocks whose ID is fbdk[].ip[...] or
// raw[].ip[...]; docs/ide.md), kept in its SystemServices: `services.get<FbdkNetwork>()`.
#pragma once

#include <string>

namespace jb::rt::fbdk {

struct FbdkNetwork {
  /// Where multicast leaves and is joined (`--fbdk-interface`): loopback unless told, so that
  /// nothing reaches the network that was not asked to.
  std::string interface = "127.0.0.1";
};

}  // namespace jb::rt::fbdk
