// The elementary types and 4diac's generic type names, made once (one object
// per name: ports and values compare types by address), and the C++ type of each.
#include <map>
#include <memory>

#include "iec_literal.hpp"
#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

namespace {

struct TypeTable {
  std::map<std::string, std::unique_ptr<DataType>> types;
  std::vector<const DataType*> ordered;

  const DataType* add(std::unique_ptr<DataType> t) {
    const DataType* raw = t.get();
    ordered.push_back(raw);
    types.emplace(literal::upper(raw->name()), std::move(t));
    return raw;
  }
  const DataType* add(const char* name, TypeKind kind, std::size_t size, std::size_t align,
                      bool trivial) {
    return add(std::make_unique<DataType>(name, kind, size, align, trivial));
  }

  TypeTable() {
    add("BOOL", TypeKind::Bool, sizeof(bool), alignof(bool), true);
    add("SINT", TypeKind::Sint, 1, 1, true);
    add("INT", TypeKind::Int, 2, 2, true);
    add("DINT", TypeKind::Dint, 4, 4, true);
    add("LINT", TypeKind::Lint, 8, 8, true);
    add("USINT", TypeKind::Usint, 1, 1, true);
    add("UINT", TypeKind::Uint, 2, 2, true);
    add("UDINT", TypeKind::Udint, 4, 4, true);
    add("ULINT", TypeKind::Ulint, 8, 8, true);
    add("BYTE", TypeKind::Byte, 1, 1, true);
    add("WORD", TypeKind::Word, 2, 2, true);
    add("DWORD", TypeKind::Dword, 4, 4, true);
    add("LWORD", TypeKind::Lword, 8, 8, true);
    add("REAL", TypeKind::Real, 4, 4, true);
    add("LREAL", TypeKind::Lreal, 8, 8, true);
    add("TIME", TypeKind::Time, 8, 8, true);
    // Dates and times of day: nanoseconds since 1970-01-01 (DATE_AND_TIME), since midnight
    // (TIME_OF_DAY), or the midnight of the day (DATE), as FORTE keeps them.
    using C = DataType::Calendar;
    for (const auto& [dt, c] :
         std::initializer_list<std::pair<const char*, C>>{{"DATE", C::Date},
                                                          {"LDATE", C::Date},
                                                          {"TIME_OF_DAY", C::TimeOfDay},
                                                          {"TOD", C::TimeOfDay},
                                                          {"LTOD", C::TimeOfDay},
                                                          {"DATE_AND_TIME", C::DateAndTime},
                                                          {"DT", C::DateAndTime},
                                                          {"LDT", C::DateAndTime}}) {
      add(DataType::make_calendar(dt, c));
    }
    add("LTIME", TypeKind::Time, 8, 8, true);
    add(DataType::make_character("CHAR", DataType::Character::Char));
    add(DataType::make_character("WCHAR", DataType::Character::Wchar));
    add("STRING", TypeKind::String, sizeof(std::string), alignof(std::string), false);
    add("WSTRING", TypeKind::Wstring, sizeof(std::string), alignof(std::string), false);
    add("ANY", TypeKind::Any, 0, 1, true);
    // 4diac's generic type names, resolved at connect time like ANY.
    for (const char* any :
         {"ANY_ELEMENTARY", "ANY_MAGNITUDE", "ANY_NUM", "ANY_REAL", "ANY_INT", "ANY_BIT",
          "ANY_STRING", "ANY_CHAR", "ANY_CHARS", "ANY_DATE", "ANY_DERIVED", "ANY_STRUCT"}) {
      add(any, TypeKind::Any, 0, 1, true);
    }
  }
};

TypeTable& table() {
  static TypeTable t;
  return t;
}

}  // namespace

const DataType* find_builtin_type(std::string_view name) {
  auto& t = table().types;
  auto it = t.find(literal::upper(name));
  return it == t.end() ? nullptr : it->second.get();
}

std::vector<const DataType*> builtin_types() {
  return table().ordered;
}

#define JB_TYPE_OF(CPP, NAME)                           \
  template <>                                           \
  const DataType& type_of<CPP>() {                      \
    static const DataType* t = find_builtin_type(NAME); \
    return *t;                                          \
  }
JB_TYPE_OF(bool, "BOOL")
JB_TYPE_OF(std::int8_t, "SINT")
JB_TYPE_OF(std::int16_t, "INT")
JB_TYPE_OF(std::int32_t, "DINT")
JB_TYPE_OF(std::int64_t, "LINT")
JB_TYPE_OF(std::uint8_t, "USINT")
JB_TYPE_OF(std::uint16_t, "UINT")
JB_TYPE_OF(std::uint32_t, "UDINT")
JB_TYPE_OF(std::uint64_t, "ULINT")
JB_TYPE_OF(Byte, "BYTE")
JB_TYPE_OF(Word, "WORD")
JB_TYPE_OF(Dword, "DWORD")
JB_TYPE_OF(Lword, "LWORD")
JB_TYPE_OF(float, "REAL")
JB_TYPE_OF(double, "LREAL")
JB_TYPE_OF(Time, "TIME")
JB_TYPE_OF(std::string, "STRING")
#undef JB_TYPE_OF

}  // namespace jb::rt
