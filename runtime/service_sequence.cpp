#include "jointblocks/runtime/service_sequence.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::rt {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(a, b - a + 1));
}

const char* attr(const tinyxml2::XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

SourceLocation at(const std::string& file, const tinyxml2::XMLElement* e) {
  return {file, e->GetLineNum(), std::string("<") + e->Name() + ">"};
}

/// The sides of a service that are not the block: what happens there is the environment's.
bool environment_side(const std::string& interface) {
  const std::string u = upper(interface);
  return u == "RESOURCE" || u == "RUNTIME ENVIRONMENT" || u == "APPLICATION" || u == "DEVICE" ||
         u == "NETWORK";
}

/// A sequence's value for a port of `type`: its IEC literal, or `NaN` for a REAL or LREAL.
/// IEC 61131-3 has no literal for a value that is not a number, yet a block's guard against one
/// (SET_TORQUE holding its last torque) must be testable: sequences alone accept `NaN`.
///
/// A generic (ANY) port takes the type its literal names: `INT#5`, `T#1s`, `'text'` (STRING),
/// `"text"` (WSTRING), `TRUE`/`FALSE` (BOOL). An untyped number is refused: which of the twelve
/// number types it is would be a guess.
Value parse_sequence_value(const DataType& type, std::string_view literal, std::string& err) {
  if (type.is_any()) {
    const std::string text = trim(literal);
    const std::string word = upper(text);
    const DataType* given = nullptr;
    const auto hash = text.find('#');
    const std::string prefix = upper(text.substr(0, hash == std::string::npos ? 0 : hash));
    const bool named = !prefix.empty() && std::all_of(prefix.begin(), prefix.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!text.empty() && text.front() == '\'') {
      given = find_builtin_type("STRING");
    } else if (!text.empty() && text.front() == '"') {
      given = find_builtin_type("WSTRING");
    } else if (named) {
      // The short prefixes of durations and dates (T#1s, LT#1s, D#2024-01-31, LD#...).
      const std::string name = prefix == "T"    ? "TIME"
                               : prefix == "LT" ? "LTIME"
                               : prefix == "D"  ? "DATE"
                               : prefix == "LD" ? "LDATE"
                                                : prefix;
      given = find_builtin_type(name);
    } else if (word == "TRUE" || word == "FALSE") {
      given = find_builtin_type("BOOL");
    }
    if (!given || given->is_any()) {
      err = "the port is generic (" + type.name() +
            "): give the value its type, as INT#5, LREAL#0.5 or T#1s";
      return {};
    }
    if (!type.accepts(*given)) {
      err = "the port is " + type.name() + ", which takes no " + given->name();
      return {};
    }
    return Value::parse(*given, text, err);
  }
  if (upper(trim(literal)) == "NAN") {
    if (type.kind() == TypeKind::Lreal) return Value::of(std::numeric_limits<double>::quiet_NaN());
    if (type.kind() == TypeKind::Real) return Value::of(std::numeric_limits<float>::quiet_NaN());
  }
  return Value::parse(type, literal, err);
}

bool is_nan(const Value& v) {
  if (!v.type()) return false;
  if (v.type()->kind() == TypeKind::Lreal) return std::isnan(v.as<double>());
  if (v.type()->kind() == TypeKind::Real) return std::isnan(v.as<float>());
  return false;
}

/// Whether an output shows what a sequence expects; an expected NaN is met by any NaN.
bool shows(const Value& actual, const Value& expected) {
  if (!actual.type()) return false;
  if (is_nan(expected)) return is_nan(actual);
  return actual.type()->equal(actual.data(), expected.data());
}

/// How a value of an output reads in a message: `CV:=5`.
std::string show(const std::string& port, const Value& v) {
  return port + ":=" + v.to_string();
}

std::string show_event(const EmittedEvent& e, const std::vector<std::string>& ports) {
  std::string out = e.event;
  std::string values;
  for (const std::string& p : ports) {
    auto it = e.data.find(p);
    if (it == e.data.end()) continue;
    values += (values.empty() ? "" : ";") + show(p, it->second);
  }
  return values.empty() ? out : out + " with " + values;
}

}  // namespace

Result<TypeService> parse_service(std::string_view xml, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    return Error{name + ":" + std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr()};
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "FBType") return Error{name + ": expected an <FBType>"};
  TypeService out;
  out.type = attr(root, "Name");
  const tinyxml2::XMLElement* service = root->FirstChildElement("Service");
  if (!service) return out;
  out.left = attr(service, "LeftInterface");
  out.right = attr(service, "RightInterface");
  for (auto* s = service->FirstChildElement("ServiceSequence"); s;
       s = s->NextSiblingElement("ServiceSequence")) {
    ServiceSequence seq;
    seq.name = attr(s, "Name");
    seq.where = at(name, s);
    if (seq.name.empty()) seq.name = "sequence " + std::to_string(out.sequences.size() + 1);
    for (auto* t = s->FirstChildElement("ServiceTransaction"); t;
         t = t->NextSiblingElement("ServiceTransaction")) {
      ServiceTransaction tr;
      tr.where = at(name, t);
      auto primitive = [&](const tinyxml2::XMLElement* p) {
        return ServicePrimitive{attr(p, "Interface"), attr(p, "Event"), attr(p, "Parameters"),
                                at(name, p)};
      };
      // No input primitive: the block acts by itself (a timer's output).
      if (const auto* in = t->FirstChildElement("InputPrimitive")) tr.input = primitive(in);
      for (auto* o = t->FirstChildElement("OutputPrimitive"); o;
           o = o->NextSiblingElement("OutputPrimitive"))
        tr.outputs.push_back(primitive(o));
      seq.transactions.push_back(std::move(tr));
    }
    out.sequences.push_back(std::move(seq));
  }
  return out;
}

Result<TypeService> load_service(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot read it"};
  std::ostringstream text;
  text << in.rdbuf();
  return parse_service(text.str(), file.string());
}

Result<std::vector<std::pair<std::string, std::string>>> parse_assignments(std::string_view text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t k = 0;
  while (k < text.size()) {
    // One `NAME := literal` up to a ';' outside quotes (a STRING may hold one).
    std::size_t end = k;
    char quote = 0;
    for (; end < text.size(); ++end) {
      const char c = text[end];
      if (quote) {
        if (c == '$' && end + 1 < text.size())
          ++end;  // an escape: $' and $" do not end the string
        else if (c == quote)
          quote = 0;
      } else if (c == '\'' || c == '"') {
        quote = c;
      } else if (c == ';') {
        break;
      }
    }
    const std::string item = trim(text.substr(k, end - k));
    k = end + 1;
    if (item.empty()) continue;
    const auto assign = item.find(":=");
    if (assign == std::string::npos) return Error{"'" + item + "' gives no value (NAME:=value)"};
    const std::string port = trim(item.substr(0, assign));
    const std::string value = trim(item.substr(assign + 2));
    if (port.empty()) return Error{"'" + item + "' names no port"};
    out.emplace_back(port, value);
  }
  return out;
}

namespace {

/// The block's own side: a primitive there is an event of the block itself; an adapter's name
/// is that plug's or socket's (its ports are `Plug.Port`); the environment's is not driven.
std::optional<std::string> port_prefix(const BlockInterface& iface, const ServicePrimitive& p) {
  for (const auto* list : {&iface.plugs, &iface.sockets})
    for (const AdapterPortInfo& a : *list)
      if (a.name == p.interface) return a.name + ".";
  if (environment_side(p.interface)) return std::nullopt;
  return std::string();
}

std::string located(const ServicePrimitive& p, const std::string& what) {
  return p.where.file + ":" + std::to_string(p.where.line) + ": " + what;
}

/// Transaction `t` driven and checked: nullopt if it passed, else how it failed or why it was
/// skipped.
std::optional<SequenceOutcome> run_transaction(const TypeService& service,
                                               const ServiceTransaction& tr, std::size_t t,
                                               BlockHarness& harness) {
  using Kind = SequenceOutcome::Kind;
  const BlockInterface& iface = harness.block().interface();
  const std::string which = "transaction " + std::to_string(t + 1);
  if (tr.input.event.empty())
    return SequenceOutcome{Kind::Skipped,
                           which +
                               " has no input primitive (the block acts by itself, after "
                               "time): a test does not drive it yet"};
  const auto in_prefix = port_prefix(iface, tr.input);
  if (!in_prefix)
    return SequenceOutcome{Kind::Skipped, which + " comes from the " + tr.input.interface +
                                              " side, which a test does not drive"};
  auto inputs = parse_assignments(tr.input.parameters);
  if (!inputs)
    return SequenceOutcome{Kind::Skipped,
                           which + ": Parameters=\"" + tr.input.parameters +
                               "\" describe rather than give values: " + inputs.error().message};
  // The inputs, checked and parsed as their ports' types before anything is set.
  for (const auto& [port, literal] : *inputs) {
    const std::string name = *in_prefix + port;
    const int i = iface.find_data_input(name);
    if (i < 0)
      return SequenceOutcome{Kind::Failed, located(tr.input, which + ": " + service.type +
                                                                 " has no data input " + name)};
    std::string err;
    // A generic input a literal has typed already is of that type from then on.
    Value v = parse_sequence_value(harness.block().data_input_type(i), literal, err);
    if (!err.empty())
      return SequenceOutcome{Kind::Failed,
                             located(tr.input, which + ": " + name + ":=" + literal + ": " + err)};
    try {
      harness.set(name, v);
    } catch (const std::invalid_argument& e) {  // a generic port of another type already
      return SequenceOutcome{Kind::Failed, located(tr.input, which + ": " + e.what())};
    }
  }
  const std::string event = *in_prefix + tr.input.event;
  if (iface.find_event_input(event) < 0)
    return SequenceOutcome{Kind::Failed, located(tr.input, which + ": " + service.type +
                                                               " has no event input " + event)};
  const std::vector<EmittedEvent> got = harness.fire(event);
  if (const std::string* fault = st::st_fault(harness.block()); fault && !fault->empty())
    return SequenceOutcome{Kind::Failed, which + ": the block stopped: " + *fault};
  // The value an event carried (WITH), or else the output as the block holds it.
  auto actual_value = [&](const EmittedEvent& e, const std::string& port) {
    auto carried = e.data.find(port);
    return carried != e.data.end() ? carried->second : harness.output(port);
  };
  // What the block's own side must show, in order (the environment's is not observed).
  std::vector<const ServicePrimitive*> expected;
  for (const ServicePrimitive& o : tr.outputs) {
    const auto prefix = port_prefix(iface, o);
    if (prefix) expected.push_back(&o);
  }
  auto describe_got = [&](std::size_t k, const std::vector<std::string>& ports) {
    return k < got.size() ? show_event(got[k], ports) : std::string("nothing");
  };
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const ServicePrimitive& o = *expected[k];
    const std::string prefix = *port_prefix(iface, o);
    const std::string out_event = prefix + o.event;
    if (iface.find_event_output(out_event) < 0)
      return SequenceOutcome{Kind::Failed, located(o, which + ": " + service.type +
                                                          " has no event output " + out_event)};
    auto values = parse_assignments(o.parameters);
    if (!values)
      return SequenceOutcome{Kind::Skipped,
                             which + ": Parameters=\"" + o.parameters +
                                 "\" describe rather than give values: " + values.error().message};
    std::vector<std::string> ports;
    std::string want = out_event;
    std::string listed;
    // Every listed output checked and parsed as its port's type before any is compared.
    std::vector<Value> expected_values;
    for (const auto& [port, literal] : *values) {
      const std::string name = prefix + port;
      ports.push_back(name);
      listed += (listed.empty() ? "" : ";") + name + ":=" + literal;
      const int i = iface.find_data_output(name);
      if (i < 0)
        return SequenceOutcome{
            Kind::Failed, located(o, which + ": " + service.type + " has no data output " + name)};
      // A generic output is of the type the block gave it (its inputs', say), where it has one.
      std::string err;
      expected_values.push_back(
          parse_sequence_value(harness.block().data_output_type(i), literal, err));
      if (!err.empty())
        return SequenceOutcome{Kind::Failed,
                               located(o, which + ": " + name + ":=" + literal + ": " + err)};
    }
    if (!listed.empty()) want += " with " + listed;
    if (k >= got.size() || got[k].event != out_event)
      return SequenceOutcome{Kind::Failed,
                             which + ": expected " + want + ", got " + describe_got(k, ports)};
    for (std::size_t v = 0; v < ports.size(); ++v) {
      const Value actual = actual_value(got[k], ports[v]);
      const Value& expect_v = expected_values[v];
      if (!shows(actual, expect_v)) {
        std::string seen;
        for (const std::string& p : ports)
          seen += (seen.empty() ? "" : ";") + show(p, actual_value(got[k], p));
        return SequenceOutcome{
            Kind::Failed, which + ": expected " + want + ", got " + out_event + " with " + seen};
      }
    }
  }
  if (got.size() > expected.size())
    return SequenceOutcome{Kind::Failed,
                           which + ": expected " +
                               (expected.empty() ? std::string("no output event, got ")
                                                 : std::to_string(expected.size()) +
                                                       " event(s), then came an extra ") +
                               describe_got(expected.size(), {}) +
                               (got.size() > expected.size() + 1 ? " and more" : "")};
  return std::nullopt;
}

}  // namespace

SequenceOutcome run_sequence(const TypeService& service, const ServiceSequence& sequence,
                             BlockHarness& harness) {
  for (std::size_t t = 0; t < sequence.transactions.size(); ++t) {
    if (auto failed = run_transaction(service, sequence.transactions[t], t, harness))
      return *failed;
  }
  return {SequenceOutcome::Kind::Passed, {}};
}

}  // namespace jb::rt

namespace jb::rt {

namespace {

std::vector<std::string> csv_cells(std::string_view line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        out.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  for (auto& cell : out) cell = trim(cell);
  return out;
}

}  // namespace

Result<std::vector<RecordedInput>> parse_input_table(std::string_view csv,
                                                     const std::string& name) {
  std::vector<RecordedInput> out;
  std::vector<std::string> header;
  int line = 0;
  std::size_t at = 0;
  while (at <= csv.size()) {
    const auto end = std::min(csv.find('\n', at), csv.size());
    const std::string_view text = csv.substr(at, end - at);
    at = end + 1;
    ++line;
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    auto cells = csv_cells(text);
    if (header.empty()) {
      header = cells;
      if (upper(header[0]) != "EVENT")
        return Error{name + ":" + std::to_string(line) +
                     ": the first line names the columns: event, then the input ports"};
      continue;
    }
    if (cells.size() > header.size())
      return Error{name + ":" + std::to_string(line) + ": " + std::to_string(cells.size()) +
                   " cells, the header has " + std::to_string(header.size())};
    if (cells[0].empty()) return Error{name + ":" + std::to_string(line) + ": no event"};
    RecordedInput r{cells[0], {}, line};
    for (std::size_t k = 1; k < cells.size(); ++k)
      if (!cells[k].empty()) r.values.emplace_back(header[k], cells[k]);
    out.push_back(std::move(r));
  }
  if (out.empty()) return Error{name + ": no event to fire"};
  return out;
}

Result<ServiceSequence> record_sequence(const std::string& name, const std::string& interface,
                                        const std::vector<RecordedInput>& inputs,
                                        BlockHarness& harness) {
  const BlockInterface& iface = harness.block().interface();
  ServiceSequence seq;
  seq.name = name;
  for (const RecordedInput& in : inputs) {
    const std::string where = "line " + std::to_string(in.line) + ": ";
    ServiceTransaction tr;
    tr.input.interface = interface;
    tr.input.event = in.event;
    for (const auto& [port, literal] : in.values) {
      const int i = iface.find_data_input(port);
      if (i < 0) return Error{where + "no data input " + port};
      std::string err;
      Value v = Value::parse(*iface.data_inputs[static_cast<std::size_t>(i)].type, literal, err);
      if (!err.empty()) return Error{where + port + ": " + err};
      harness.set(port, v);
      tr.input.parameters += port + ":=" + v.to_string() + ";";
    }
    if (iface.find_event_input(in.event) < 0) return Error{where + "no event input " + in.event};
    for (const EmittedEvent& e : harness.fire(in.event)) {
      ServicePrimitive o;
      o.interface = interface;
      o.event = e.event;
      // The values in the order of the interface's outputs.
      for (const DataPortInfo& d : iface.data_outputs) {
        auto it = e.data.find(d.name);
        if (it != e.data.end()) o.parameters += d.name + ":=" + it->second.to_string() + ";";
      }
      tr.outputs.push_back(std::move(o));
    }
    if (const std::string* fault = st::st_fault(harness.block()); fault && !fault->empty())
      return Error{where + "the block stopped: " + *fault};
    seq.transactions.push_back(std::move(tr));
  }
  return seq;
}

Result<std::string> with_sequence(std::string_view fbt, const ServiceSequence& sequence,
                                  const std::string& interface) {
  std::string xml = "    <ServiceSequence Name=\"" + xml_escape(sequence.name) +
                    "\" Comment=\"recorded by jb test --record\">\n";
  auto primitive = [&](const char* tag, const ServicePrimitive& p) {
    xml += std::string("        <") + tag + " Event=\"" + xml_escape(p.event) + "\" Interface=\"" +
           xml_escape(p.interface) + "\" Parameters=\"" + xml_escape(p.parameters) + "\"/>\n";
  };
  for (const ServiceTransaction& t : sequence.transactions) {
    xml += "      <ServiceTransaction>\n";
    primitive("InputPrimitive", t.input);
    for (const ServicePrimitive& o : t.outputs) primitive("OutputPrimitive", o);
    xml += "      </ServiceTransaction>\n";
  }
  xml += "    </ServiceSequence>\n";
  std::string text(fbt);
  if (const auto close = text.find("</Service>"); close != std::string::npos) {
    // Before the line that closes the Service.
    const auto line_start = text.rfind('\n', close);
    text.insert(line_start == std::string::npos ? close : line_start + 1, xml);
    return text;
  }
  const std::string service = "  <Service LeftInterface=\"" + xml_escape(interface) +
                              "\" RightInterface=\"RESOURCE\">\n" + xml + "  </Service>\n";
  if (const auto empty = text.find("<Service"); empty != std::string::npos) {
    // An empty <Service .../>: replaced, from its line's start to its end.
    const auto end = text.find("/>", empty);
    if (end == std::string::npos) return Error{"a <Service> that is not closed"};
    const auto line_start = text.rfind('\n', empty);
    const std::size_t from = line_start == std::string::npos ? empty : line_start + 1;
    std::size_t to = end + 2;
    if (to < text.size() && text[to] == '\n') ++to;
    text.replace(from, to - from, service);
    return text;
  }
  const auto type_end = text.rfind("</FBType>");
  if (type_end == std::string::npos) return Error{"no </FBType>: not a block type"};
  const auto line_start = text.rfind('\n', type_end);
  text.insert(line_start == std::string::npos ? type_end : line_start + 1, service);
  return text;
}

}  // namespace jb::rt
