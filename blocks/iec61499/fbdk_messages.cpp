// A communication block's message in FORTE's fbdk encoding (fbdk_messages.hpp).
#include "fbdk_messages.hpp"

#include <cstring>
#include <memory>

#include "jointblocks/runtime/fbdk_asn1.hpp"

namespace jb::rt::fbdk {

namespace {

std::string port_name(const char* prefix, std::size_t i) {
  return std::string(prefix) + "_" + std::to_string(i + 1);
}

std::string what_is_wrong(Asn1Error e, const DataType& t, std::uint8_t tag) {
  switch (e) {
    case Asn1Error::WrongTag:
      return "is " + t.name() + ", received " + tag_name(tag);
    case Asn1Error::Truncated:
      return "the message ends inside its value";
    case Asn1Error::BadLength:
      return "is " + t.name() + ", received an array of another length";
    case Asn1Error::BadText:
      return "received text it cannot read";
    case Asn1Error::OutOfRange:
      return "received a time out of its range";
    default:
      return "has a type that does not travel";
  }
}

}  // namespace

std::string check_ports(std::span<const DataType* const> types, bool raw, const char* prefix) {
  if (raw) {
    if (types.size() != 1 || !types[0] || types[0]->kind() != TypeKind::String)
      return std::string("raw[] carries one STRING: ") + prefix + "_1 only, of type STRING";
    return {};
  }
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (!types[i] || types[i]->is_any())
      return port_name(prefix, i) + " is connected to nothing: its type is not known";
    if (!tag_of(*types[i]))
      return port_name(prefix, i) + " is " + types[i]->name() + ", which FORTE's encoding lacks";
  }
  return {};
}

std::size_t message_capacity(std::span<const DataType* const> types, bool raw) {
  if (raw) return kMaxMessageString;
  std::size_t n = 0;
  for (const DataType* t : types) n += capacity(*t);
  return n == 0 ? 1 : n;
}

std::size_t encode_message(std::span<const Value* const> values, bool raw,
                           std::span<std::byte> out) {
  if (raw) {
    const auto& s = values[0]->as<std::string>();
    if (s.size() > out.size()) return 0;
    std::memcpy(out.data(), s.data(), s.size());
    return s.size();
  }
  if (values.empty()) {
    if (out.empty()) return 0;
    out[0] = std::byte{kNull};
    return 1;
  }
  std::size_t used = 0;
  for (const Value* v : values) {
    const std::size_t n = encode_point(*v->type(), v->data(), out.subspan(used));
    if (n == 0) return 0;
    used += n;
  }
  return used;
}

Result<bool> decode_message(std::span<const std::byte> message, std::span<Value* const> out,
                            bool raw) {
  if (raw) {
    out[0]->as<std::string>().assign(reinterpret_cast<const char*>(message.data()), message.size());
    return true;
  }
  if (out.empty()) {
    if (message.size() == 1 && std::to_integer<std::uint8_t>(message[0]) == kNull) return true;
    return Error{"expected no values (ASN.1 NULL), received " + std::to_string(message.size()) +
                 " bytes"};
  }
  std::size_t at = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const DataType& t = *out[i]->type();
    const Asn1Decoded d = decode_point(t, message.subspan(at), out[i]->data());
    if (d.error != Asn1Error::None)
      return Error{port_name("RD", i) + " " + what_is_wrong(d.error, t, d.tag)};
    at += d.used;
  }
  if (at != message.size())
    return Error{"received " + std::to_string(message.size() - at) + " bytes more than RD_1..RD_" +
                 std::to_string(out.size()) + " take"};
  return true;
}

Framer framer_for(std::vector<const DataType*> types, bool raw) {
  if (raw) return [](std::span<const std::byte> in) { return in.size(); };
  auto scratch = std::make_shared<std::vector<Value>>();
  for (const DataType* t : types) scratch->emplace_back(*t);
  return [scratch](std::span<const std::byte> in) -> std::size_t {
    if (scratch->empty()) {
      if (in.empty()) return 0;
      return std::to_integer<std::uint8_t>(in[0]) == kNull ? 1 : SIZE_MAX;
    }
    std::size_t at = 0;
    for (Value& v : *scratch) {
      const Asn1Decoded d = decode_point(*v.type(), in.subspan(at), v.data());
      if (d.error == Asn1Error::Truncated) return 0;
      if (d.error != Asn1Error::None) return SIZE_MAX;
      at += d.used;
    }
    return at;
  };
}

}  // namespace jb::rt::fbdk
