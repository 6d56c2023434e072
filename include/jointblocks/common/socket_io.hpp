// Writing all of a message to a stream socket, as the management port and FORTE's IP layer both
// need: a short write is continued, an interrupted one retried, and a peer that has gone makes it
// false (never SIGPIPE).
#pragma once

#include <cstddef>
#include <span>

namespace jb {

/// Sends every byte; false if the connection failed first.
bool send_all(int fd, std::span<const std::byte> bytes);

}  // namespace jb
