// An owning, type-erased value: parameters, generic (ANY) ports, harness inputs.
#pragma once

#include <string>
#include <string_view>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

class Value {
 public:
  Value() = default;
  explicit Value(const DataType& type);
  Value(const Value& other);
  Value& operator=(const Value& other);
  Value(Value&& other) noexcept;
  Value& operator=(Value&& other) noexcept;
  ~Value();

  /// A value of `type` from an IEC literal; on failure `error` holds the reason.
  static Value parse(const DataType& type, std::string_view literal, std::string& error);
  template <class T>
  static Value of(const T& v) {
    Value out(type_of<T>());
    *static_cast<T*>(out.data()) = v;
    return out;
  }

  bool empty() const { return type_ == nullptr; }
  const DataType* type() const { return type_; }
  void* data() { return data_; }
  const void* data() const { return data_; }
  template <class T>
  const T& as() const {
    return *static_cast<const T*>(data_);
  }
  template <class T>
  T& as() {
    return *static_cast<T*>(data_);
  }
  std::string to_string() const { return type_ ? type_->format(data_) : std::string(); }
  bool operator==(const Value& other) const {
    return type_ == other.type_ && (type_ == nullptr || type_->equal(data_, other.data_));
  }

 private:
  void release();
  const DataType* type_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace jb::rt
