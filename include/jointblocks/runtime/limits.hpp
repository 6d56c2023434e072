// The bounds on everything an input file sizes. A file that asks for more is an error naming
// the file, line and element, never an exhausted memory: PUBLISH_100000000 would otherwise
// build 10^8 ports, an ArraySize of 2^31 a 16 GB value, a composite of ten composites of ten
// ... an exponential network. Each bound is far above what a real 4diac project uses.
#pragma once

#include <cstddef>

namespace jb::rt {

/// Data ports of one generic block (PUBLISH_n, SUBSCRIBE_n, CLIENT_m_n, CSV_WRITER_n, ...).
inline constexpr int kMaxGenericPorts = 256;
/// Elements of one array type, and the magnitude of its bounds.
inline constexpr long long kMaxArrayElements = 1 << 20;
/// Dimensions of one array (an ArraySize "0..1, 0..2", ARRAY [0..1, 0..2] in VAR_TEMP).
inline constexpr std::size_t kMaxArrayDimensions = 16;
/// Bytes of one value (an array, a struct): 1 MiB.
inline constexpr std::size_t kMaxValueBytes = std::size_t{1} << 20;
/// Blocks a system or a type expands to, counting the blocks inside composites.
inline constexpr std::size_t kMaxBlocks = std::size_t{1} << 18;
/// Levels of composites inside composites.
inline constexpr int kMaxCompositeDepth = 64;

}  // namespace jb::rt
