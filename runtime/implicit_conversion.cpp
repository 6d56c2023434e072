#include "jointblocks/runtime/implicit_conversion.hpp"

#include <cstdint>

#include "st/nodes.hpp"  // the engine's loads and stores of an integer by its kind

namespace jb::rt {

void convert_implicitly(const DataType& from_type, const void* from, const DataType& to_type,
                        void* to) {
  const TypeKind f = from_type.kind(), t = to_type.kind();
  if (f == t && from_type.size() == to_type.size()) {
    from_type.copy(to, from);  // one layout under two names: DT and DATE_AND_TIME
    return;
  }
  if (t == TypeKind::Real || t == TypeKind::Lreal) {
    const double v = f == TypeKind::Real    ? *static_cast<const float*>(from)
                     : f == TypeKind::Lreal ? *static_cast<const double*>(from)
                                            : static_cast<double>(st::load_int(f, from));
    if (t == TypeKind::Real)
      *static_cast<float*>(to) = static_cast<float>(v);
    else
      *static_cast<double*>(to) = v;
    return;
  }
  st::store_int(t, to, st::load_int(f, from));
}

}  // namespace jb::rt
