// IEC 61131-3 data types as the runtime sees them: a descriptor per type that knows the size,
// alignment and the operations on a value in raw storage. Block code uses plain C++ types
// (bool, int16_t, double, std::string; a library its own, as the joint blocks their Eigen
// vectors through type_of<T>()); the runtime moves values through the
// descriptor, so a connection never needs to know the C++ type.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jb::rt {

/// The cache line: blocks start on one, and so does a value (a port's, a connection's) of this
/// size or more, so that an event reads whole lines and copies move equally aligned ones.
inline constexpr std::size_t kCacheLine = 64;

enum class TypeKind : std::uint8_t {
  Bool,
  Sint,
  Int,
  Dint,
  Lint,
  Usint,
  Uint,
  Udint,
  Ulint,
  Byte,
  Word,
  Dword,
  Lword,
  Real,
  Lreal,
  Time,
  String,
  Wstring,
  Array,
  Struct,
  Any,  ///< a generic port: takes the type of what it is connected to
};

/// IEC bit strings are distinct types from unsigned integers.
struct Byte {
  std::uint8_t bits = 0;
  bool operator==(const Byte&) const = default;
};
struct Word {
  std::uint16_t bits = 0;
  bool operator==(const Word&) const = default;
};
struct Dword {
  std::uint32_t bits = 0;
  bool operator==(const Dword&) const = default;
};
struct Lword {
  std::uint64_t bits = 0;
  bool operator==(const Lword&) const = default;
};
/// TIME, in nanoseconds.
struct Time {
  std::int64_t ns = 0;
  bool operator==(const Time&) const = default;
  auto operator<=>(const Time&) const = default;
};

class DataType {
 public:
  struct Field {
    std::string name;
    const DataType* type;
    std::size_t offset;
    /// Its declared initial value (a literal of its type; empty: zero): what a value of the
    /// struct starts with, as IEC 61131-3 has a structure's element initialisations.
    std::string initial = {};
  };

  const std::string& name() const { return name_; }
  TypeKind kind() const { return kind_; }
  std::size_t size() const { return size_; }
  std::size_t align() const { return align_; }
  bool is_any() const { return kind_ == TypeKind::Any; }
  /// For a generic type (ANY, ANY_BIT, ANY_NUM, ...): whether a port of it may take type `t`, as
  /// IEC 61131-3's hierarchy of generic types has it. A concrete type accepts only itself.
  bool accepts(const DataType& t) const;
  bool is_elementary() const { return kind_ < TypeKind::Array; }
  bool is_numeric() const;
  bool is_integer() const;
  const DataType* element() const { return element_; }  ///< arrays
  int length() const { return length_; }                ///< arrays
  int lower_bound() const { return lower_; }            ///< arrays: ARRAY [lower..lower+length-1]
  const std::vector<Field>& fields() const { return fields_; }  ///< structs

  void construct(void* p) const;  ///< default (zero) value
  void destroy(void* p) const;
  /// Copies a value of this type. Plain types are a memcpy: the event path's only data cost.
  void copy(void* dst, const void* src) const {
    if (trivial_) {
      std::memcpy(dst, src, size_);
    } else {
      copy_slow(dst, src);
    }
  }
  /// Whether a value is its bytes (copy() is a memcpy of size()): no strings, nothing owned.
  bool trivially_copyable() const { return trivial_; }
  bool equal(const void* a, const void* b) const;
  /// The value in IEC literal syntax (e.g. `T#1s500ms`, `'text'`, `[1.0, 2.0]`).
  std::string format(const void* p) const;
  /// Parses an IEC literal into `p` (constructed); returns an empty string or the reason.
  std::string parse(std::string_view literal, void* p) const;

  // Built by the type table below.
  DataType(std::string name, TypeKind kind, std::size_t size, std::size_t align, bool trivial);
  static std::unique_ptr<DataType> make_array(std::string name, const DataType* element, int lower,
                                              int length);
  static std::unique_ptr<DataType> make_struct(std::string name, std::vector<Field> fields);
  /// DATE, TIME_OF_DAY and DATE_AND_TIME (and their L- forms): nanoseconds in a ULINT, since
  /// 1970-01-01 (DATE: its midnight) or since midnight (TIME_OF_DAY), written as IEC literals
  /// D#2024-01-31, TOD#12:30:15.25, DT#2024-01-31-12:30:15.25.
  enum class Calendar : std::uint8_t { None, Date, TimeOfDay, DateAndTime };
  static std::unique_ptr<DataType> make_calendar(std::string name, Calendar calendar);
  Calendar calendar() const { return calendar_; }
  /// CHAR and WCHAR: one character, a USINT (a byte) or a UINT (a UTF-16 code unit) in storage,
  /// written as literals 'a' and "a" (CHAR#'a', WCHAR#"a", with $ escapes: '$41', "$00E9").
  enum class Character : std::uint8_t { None, Char, Wchar };
  static std::unique_ptr<DataType> make_character(std::string name, Character character);
  Character character() const { return character_; }
  /// A type a file names but nothing defines (no .dtp): its interface still loads; giving such a
  /// port a value or a connection is an error.
  static std::unique_ptr<DataType> make_unresolved(std::string name);
  bool unresolved() const { return unresolved_; }

 private:
  void copy_slow(void* dst, const void* src) const;

  std::string name_;
  TypeKind kind_;
  std::size_t size_;
  std::size_t align_;
  bool trivial_;
  const DataType* element_ = nullptr;
  int lower_ = 0;
  int length_ = 0;
  std::vector<Field> fields_;
  bool unresolved_ = false;
  Calendar calendar_ = Calendar::None;
  Character character_ = Character::None;
};

/// A WCHAR's code unit from the UTF-8 bytes of one character of the Basic Multilingual Plane
/// (how a WSTRING holds its text here); nothing if the bytes are not exactly one such character.
std::optional<std::uint16_t> wchar_of_utf8(std::string_view bytes);
/// The UTF-8 bytes of a WCHAR's code unit (a lone surrogate as U+FFFD).
std::string utf8_of_wchar(std::uint16_t unit);

/// Whether values of `a` and `b` are of one type: the same type, or arrays of the same bounds of
/// such elements. Every type file makes its own ARRAY [0..1] OF LREAL for an ArraySize, and a
/// port of one connects to a port of another's.
bool same_type(const DataType& a, const DataType& b);

/// The elementary types and the generic ones (ANY...), by IEC name (case-insensitive); null if
/// unknown. A library's own named types (the joint blocks' VEC3...MAT6) are in its registry.
const DataType* find_builtin_type(std::string_view name);
/// All built-in types (for `jb types --export`).
std::vector<const DataType*> builtin_types();

/// The descriptor of a C++ type used by block code.
template <class T>
const DataType& type_of();

}  // namespace jb::rt
