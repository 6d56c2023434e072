// A value carried across a connection whose ends have different types that IEC 61131-3 lets one
// become the other implicitly (Ed. 3, table 11): SINT to INT to DINT to LINT, an unsigned integer
// to a wider unsigned or signed one, integers to REAL (16 bits and less) or LREAL (32 and less),
// REAL to LREAL, BOOL and bit strings to wider bit strings. Which pairs convert is decided by the
// one rule the ST compiler applies too (st::converts_implicitly); a narrowing stays an error.
#pragma once

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

/// Writes `from` (a value of `from_type`) into `to` as a value of `to_type`. Both are elementary
/// and `from_type` converts implicitly to `to_type`; every such value is exact in the result.
void convert_implicitly(const DataType& from_type, const void* from, const DataType& to_type,
                        void* to);

}  // namespace jb::rt
