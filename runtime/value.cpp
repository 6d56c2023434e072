#include "jointblocks/runtime/value.hpp"

#include <algorithm>
#include <initializer_list>
#include <new>
#include <utility>

namespace jb::rt {

namespace {
// A value of a cache line or more starts on one (kCacheLine).
std::size_t alignment(const DataType& t) {
  return std::max<std::size_t>(
      {t.align(), alignof(double), t.size() >= kCacheLine ? kCacheLine : std::size_t{0}});
}
void* allocate(const DataType& t) {
  const std::size_t size = t.size() == 0 ? 1 : t.size();
  return ::operator new(size, std::align_val_t(alignment(t)));
}
void deallocate(const DataType& t, void* p) {
  ::operator delete(p, std::align_val_t(alignment(t)));
}
}  // namespace

Value::Value(const DataType& type) : type_(&type), data_(allocate(type)) {
  type.construct(data_);
}

Value::Value(const Value& other) {
  if (other.type_) {
    type_ = other.type_;
    data_ = allocate(*type_);
    type_->construct(data_);
    type_->copy(data_, other.data_);
  }
}

Value& Value::operator=(const Value& other) {
  if (this == &other) return *this;
  if (type_ != other.type_) {
    release();
    if (other.type_) {
      type_ = other.type_;
      data_ = allocate(*type_);
      type_->construct(data_);
    }
  }
  if (type_) type_->copy(data_, other.data_);
  return *this;
}

Value::Value(Value&& other) noexcept
    : type_(std::exchange(other.type_, nullptr)), data_(std::exchange(other.data_, nullptr)) {}

Value& Value::operator=(Value&& other) noexcept {
  if (this != &other) {
    release();
    type_ = std::exchange(other.type_, nullptr);
    data_ = std::exchange(other.data_, nullptr);
  }
  return *this;
}

Value::~Value() {
  release();
}

void Value::release() {
  if (type_) {
    type_->destroy(data_);
    deallocate(*type_, data_);
  }
  type_ = nullptr;
  data_ = nullptr;
}

Value Value::parse(const DataType& type, std::string_view literal, std::string& error) {
  Value v(type);
  error = type.parse(literal, v.data());
  return v;
}

}  // namespace jb::rt
