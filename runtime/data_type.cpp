#include "jointblocks/runtime/data_type.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>

#include "iec_literal.hpp"

namespace jb::rt {

using namespace literal;

DataType::DataType(std::string name, TypeKind kind, std::size_t size, std::size_t align,
                   bool trivial)
    : name_(std::move(name)), kind_(kind), size_(size), align_(align), trivial_(trivial) {}

std::unique_ptr<DataType> DataType::make_array(std::string name, const DataType* element, int lower,
                                               int length) {
  auto t = std::make_unique<DataType>(std::move(name), TypeKind::Array,
                                      element->size() * static_cast<std::size_t>(length),
                                      element->align(), element->trivial_);
  t->element_ = element;
  t->lower_ = lower;
  t->length_ = length;
  return t;
}

std::unique_ptr<DataType> DataType::make_struct(std::string name, std::vector<Field> fields) {
  std::size_t offset = 0;
  std::size_t align = 1;
  bool trivial = true;
  for (auto& f : fields) {
    offset = (offset + f.type->align() - 1) / f.type->align() * f.type->align();
    f.offset = offset;
    offset += f.type->size();
    align = std::max(align, f.type->align());
    trivial = trivial && f.type->trivial_;
  }
  const std::size_t size = (offset + align - 1) / align * align;
  auto t = std::make_unique<DataType>(std::move(name), TypeKind::Struct, size, align, trivial);
  t->fields_ = std::move(fields);
  return t;
}

std::unique_ptr<DataType> DataType::make_calendar(std::string name, Calendar calendar) {
  auto t = std::make_unique<DataType>(std::move(name), TypeKind::Ulint, 8, 8, true);
  t->calendar_ = calendar;
  return t;
}

std::unique_ptr<DataType> DataType::make_character(std::string name, Character character) {
  const bool wide = character == Character::Wchar;
  auto t = std::make_unique<DataType>(std::move(name), wide ? TypeKind::Uint : TypeKind::Usint,
                                      wide ? 2 : 1, wide ? 2 : 1, true);
  t->character_ = character;
  return t;
}

std::unique_ptr<DataType> DataType::make_unresolved(std::string name) {
  auto t = make_struct(std::move(name), {});
  t->unresolved_ = true;
  return t;
}

bool DataType::is_numeric() const {
  return kind_ >= TypeKind::Sint && kind_ <= TypeKind::Lreal &&
         !(kind_ >= TypeKind::Byte && kind_ <= TypeKind::Lword) && character_ == Character::None;
}
bool DataType::is_integer() const {
  return kind_ >= TypeKind::Sint && kind_ <= TypeKind::Ulint && character_ == Character::None;
}

bool DataType::accepts(const DataType& t) const {
  if (kind_ != TypeKind::Any) return &t == this;
  if (t.is_any()) return false;
  const TypeKind k = t.kind();
  const bool date = t.calendar() != Calendar::None;  // kept in an integer, but not ANY_INT
  const bool number = t.is_numeric() && !date;
  const bool bits = k == TypeKind::Bool || (k >= TypeKind::Byte && k <= TypeKind::Lword);
  if (name_ == "ANY") return true;
  if (name_ == "ANY_DERIVED") return !t.is_elementary();
  if (name_ == "ANY_STRUCT") return k == TypeKind::Struct;
  if (name_ == "ANY_ELEMENTARY") return t.is_elementary();
  if (name_ == "ANY_MAGNITUDE") return number || k == TypeKind::Time;
  if (name_ == "ANY_NUM") return number;
  if (name_ == "ANY_REAL") return number && !t.is_integer();
  if (name_ == "ANY_INT") return number && t.is_integer();
  if (name_ == "ANY_BIT") return bits;
  const bool text = k == TypeKind::String || k == TypeKind::Wstring;
  if (name_ == "ANY_STRING") return text;
  if (name_ == "ANY_CHAR") return t.character() != Character::None;
  if (name_ == "ANY_CHARS") return text || t.character() != Character::None;
  if (name_ == "ANY_DATE") return date;
  return true;  // a generic name this table does not know: as ANY
}

void DataType::construct(void* p) const {
  switch (kind_) {
    case TypeKind::String:
    case TypeKind::Wstring:
      new (p) std::string();
      return;
    case TypeKind::Array:
      for (int i = 0; i < length_; ++i)
        element_->construct(static_cast<char*>(p) + i * element_->size());
      return;
    case TypeKind::Struct:
      for (const auto& f : fields_) {
        char* at = static_cast<char*>(p) + f.offset;
        f.type->construct(at);
        // Checked when the type was made (the .dtp's loader): it parses.
        if (!f.initial.empty()) (void)f.type->parse(f.initial, at);
      }
      return;
    default:
      std::memset(p, 0, size_);
  }
}

void DataType::destroy(void* p) const {
  switch (kind_) {
    case TypeKind::String:
    case TypeKind::Wstring:
      static_cast<std::string*>(p)->~basic_string();
      return;
    case TypeKind::Array:
      if (!trivial_) {
        for (int i = 0; i < length_; ++i)
          element_->destroy(static_cast<char*>(p) + i * element_->size());
      }
      return;
    case TypeKind::Struct:
      for (const auto& f : fields_) f.type->destroy(static_cast<char*>(p) + f.offset);
      return;
    default:
      return;
  }
}

void DataType::copy_slow(void* dst, const void* src) const {
  switch (kind_) {
    case TypeKind::String:
    case TypeKind::Wstring:
      // Assignment reuses the destination's capacity: no allocation once it is large enough.
      *static_cast<std::string*>(dst) = *static_cast<const std::string*>(src);
      return;
    case TypeKind::Array:
      for (int i = 0; i < length_; ++i) {
        const std::size_t off = static_cast<std::size_t>(i) * element_->size();
        element_->copy(static_cast<char*>(dst) + off, static_cast<const char*>(src) + off);
      }
      return;
    case TypeKind::Struct:
      for (const auto& f : fields_) {
        f.type->copy(static_cast<char*>(dst) + f.offset, static_cast<const char*>(src) + f.offset);
      }
      return;
    default:
      std::memcpy(dst, src, size_);
  }
}

bool DataType::equal(const void* a, const void* b) const {
  switch (kind_) {
    case TypeKind::String:
    case TypeKind::Wstring:
      return *static_cast<const std::string*>(a) == *static_cast<const std::string*>(b);
    case TypeKind::Real:
      return *static_cast<const float*>(a) == *static_cast<const float*>(b);
    case TypeKind::Lreal:
      return *static_cast<const double*>(a) == *static_cast<const double*>(b);
    case TypeKind::Bool:
      return *static_cast<const bool*>(a) == *static_cast<const bool*>(b);
    case TypeKind::Array:
      for (int i = 0; i < length_; ++i) {
        const std::size_t off = static_cast<std::size_t>(i) * element_->size();
        if (!element_->equal(static_cast<const char*>(a) + off, static_cast<const char*>(b) + off))
          return false;
      }
      return true;
    case TypeKind::Struct:
      for (const auto& f : fields_) {
        if (!f.type->equal(static_cast<const char*>(a) + f.offset,
                           static_cast<const char*>(b) + f.offset)) {
          return false;
        }
      }
      return true;
    default:
      return std::memcmp(a, b, size_) == 0;
  }
}

std::string DataType::format(const void* p) const {
  char buf[32];
  switch (kind_) {
    case TypeKind::Bool:
      return *static_cast<const bool*>(p) ? "TRUE" : "FALSE";
    case TypeKind::Sint:
      return int_to_string<std::int8_t>(p);
    case TypeKind::Int:
      return int_to_string<std::int16_t>(p);
    case TypeKind::Dint:
      return int_to_string<std::int32_t>(p);
    case TypeKind::Lint:
      return int_to_string<std::int64_t>(p);
    case TypeKind::Usint:
      if (character_ == Character::Char) return format_char(*static_cast<const std::uint8_t*>(p));
      return int_to_string<std::uint8_t>(p);
    case TypeKind::Uint:
      if (character_ == Character::Wchar)
        return format_wchar(*static_cast<const std::uint16_t*>(p));
      return int_to_string<std::uint16_t>(p);
    case TypeKind::Udint:
      return int_to_string<std::uint32_t>(p);
    case TypeKind::Ulint:
      if (calendar_ != Calendar::None) return format_calendar(calendar_, p);
      return int_to_string<std::uint64_t>(p);
    case TypeKind::Byte:
      std::snprintf(buf, sizeof buf, "16#%X", static_cast<const Byte*>(p)->bits);
      return buf;
    case TypeKind::Word:
      std::snprintf(buf, sizeof buf, "16#%X", static_cast<const Word*>(p)->bits);
      return buf;
    case TypeKind::Dword:
      std::snprintf(buf, sizeof buf, "16#%X",
                    static_cast<unsigned>(static_cast<const Dword*>(p)->bits));
      return buf;
    case TypeKind::Lword:
      std::snprintf(buf, sizeof buf, "16#%llX",
                    static_cast<unsigned long long>(static_cast<const Lword*>(p)->bits));
      return buf;
    case TypeKind::Real:
      return format_real(*static_cast<const float*>(p));
    case TypeKind::Lreal:
      return format_real(*static_cast<const double*>(p));
    case TypeKind::Time:
      return format_time(static_cast<const Time*>(p)->ns);
    case TypeKind::String:
      return format_string(*static_cast<const std::string*>(p), '\'');
    case TypeKind::Wstring:
      return format_string(*static_cast<const std::string*>(p), '"');
    case TypeKind::Array: {
      std::string out = "[";
      for (int i = 0; i < length_; ++i) {
        if (i) out += ", ";
        out += element_->format(static_cast<const char*>(p) +
                                static_cast<std::size_t>(i) * element_->size());
      }
      return out + "]";
    }
    case TypeKind::Struct: {
      std::string out = "(";
      for (std::size_t i = 0; i < fields_.size(); ++i) {
        if (i) out += ", ";
        out += fields_[i].name +
               " := " + fields_[i].type->format(static_cast<const char*>(p) + fields_[i].offset);
      }
      return out + ")";
    }
    case TypeKind::Any:
      return "";
  }
  return "";
}

std::string DataType::parse(std::string_view literal, void* p) const {
  if (unresolved_)
    return "data type '" + name_ + "' is not defined (no " + name_ + ".dtp on the type path)";
  const std::string bad = "'" + std::string(literal) + "' is not a valid " + name_ + " literal";
  const std::string_view s = trim(literal);
  switch (kind_) {
    case TypeKind::Bool: {
      const std::string u = upper(strip_type_prefix(s));
      if (u == "TRUE" || u == "1")
        *static_cast<bool*>(p) = true;
      else if (u == "FALSE" || u == "0")
        *static_cast<bool*>(p) = false;
      else
        return bad;
      return {};
    }
    case TypeKind::Sint:
      return parse_int_into<std::int8_t>(s, p) ? "" : bad;
    case TypeKind::Int:
      return parse_int_into<std::int16_t>(s, p) ? "" : bad;
    case TypeKind::Dint:
      return parse_int_into<std::int32_t>(s, p) ? "" : bad;
    case TypeKind::Lint:
      return parse_int_into<std::int64_t>(s, p) ? "" : bad;
    case TypeKind::Usint:
      if (character_ == Character::Char) {
        std::uint16_t c = 0;
        if (!parse_character(s, false, c)) return bad + " (one character: 'a', '$41')";
        *static_cast<std::uint8_t*>(p) = static_cast<std::uint8_t>(c);
        return {};
      }
      return parse_int_into<std::uint8_t>(s, p) ? "" : bad;
    case TypeKind::Uint:
      if (character_ == Character::Wchar) {
        std::uint16_t c = 0;
        if (!parse_character(s, true, c)) return bad + " (one character: \"a\", \"$00E9\")";
        *static_cast<std::uint16_t*>(p) = c;
        return {};
      }
      return parse_int_into<std::uint16_t>(s, p) ? "" : bad;
    case TypeKind::Udint:
      return parse_int_into<std::uint32_t>(s, p) ? "" : bad;
    case TypeKind::Ulint:
      if (calendar_ != Calendar::None) return parse_calendar(calendar_, s, p) ? "" : bad;
      return parse_int_into<std::uint64_t>(s, p) ? "" : bad;
    case TypeKind::Byte:
      return parse_int_into<std::uint8_t>(s, p) ? "" : bad;
    case TypeKind::Word:
      return parse_int_into<std::uint16_t>(s, p) ? "" : bad;
    case TypeKind::Dword:
      return parse_int_into<std::uint32_t>(s, p) ? "" : bad;
    case TypeKind::Lword:
      return parse_int_into<std::uint64_t>(s, p) ? "" : bad;
    case TypeKind::Real: {
      double v = 0;
      if (!parse_real(s, v)) return bad;
      *static_cast<float*>(p) = static_cast<float>(v);
      return {};
    }
    case TypeKind::Lreal: {
      double v = 0;
      if (!parse_real(s, v)) return bad;
      *static_cast<double*>(p) = v;
      return {};
    }
    case TypeKind::Time: {
      std::int64_t ns = 0;
      if (!parse_time(s, ns)) return bad;
      static_cast<Time*>(p)->ns = ns;
      return {};
    }
    case TypeKind::String:
      return parse_string(s, *static_cast<std::string*>(p), '\'') ? "" : bad;
    case TypeKind::Wstring:
      return parse_string(s, *static_cast<std::string*>(p), '"') ? "" : bad;
    case TypeKind::Array: {
      std::vector<std::string_view> parts;
      if (!split_aggregate(s, '[', ']', parts)) return bad + " (expected [v1, v2, ...])";
      if (static_cast<int>(parts.size()) > length_) {
        return bad + " (" + std::to_string(parts.size()) + " values for " +
               std::to_string(length_) + ")";
      }
      for (std::size_t i = 0; i < parts.size(); ++i) {
        if (auto e = element_->parse(parts[i], static_cast<char*>(p) + i * element_->size());
            !e.empty()) {
          return bad + ": element " + std::to_string(i) + ": " + e;
        }
      }
      return {};
    }
    case TypeKind::Struct: {
      std::vector<std::string_view> parts;
      if (!split_aggregate(s, '(', ')', parts)) return bad + " (expected (field := value, ...))";
      for (auto part : parts) {
        const auto assign = part.find(":=");
        if (assign == std::string_view::npos) return bad + " (expected field := value)";
        const std::string field = upper(trim(part.substr(0, assign)));
        auto it = std::find_if(fields_.begin(), fields_.end(),
                               [&](const Field& f) { return upper(f.name) == field; });
        if (it == fields_.end())
          return bad + " (no field " + std::string(trim(part.substr(0, assign))) + ")";
        if (auto e = it->type->parse(part.substr(assign + 2), static_cast<char*>(p) + it->offset);
            !e.empty()) {
          return bad + ": " + e;
        }
      }
      return {};
    }
    case TypeKind::Any:
      return "a value for a generic (ANY) port needs a connection to give it a type";
  }
  return bad;
}

bool same_type(const DataType& a, const DataType& b) {
  if (&a == &b) return true;
  return a.kind() == TypeKind::Array && b.kind() == TypeKind::Array &&
         a.lower_bound() == b.lower_bound() && a.length() == b.length() &&
         same_type(*a.element(), *b.element());
}

}  // namespace jb::rt
