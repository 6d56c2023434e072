#include "jointblocks/runtime/type_writer.hpp"

#include <sstream>

#include "jointblocks/common/xml_escape.hpp"

namespace jb::rt {

namespace {

void write_interface(std::ostream& os, const BlockInterface& iface) {
  auto events = [&](const char* tag, const std::vector<EventPortInfo>& evs,
                    const std::vector<DataPortInfo>& data) {
    if (evs.empty()) return;
    os << "    <" << tag << ">\n";
    for (const auto& e : evs) {
      os << "      <Event Name=\"" << xml_escape(e.name) << "\" Type=\"Event\">\n";
      for (int w : e.with)
        os << "        <With Var=\"" << xml_escape(data[static_cast<std::size_t>(w)].name)
           << "\"/>\n";
      os << "      </Event>\n";
    }
    os << "    </" << tag << ">\n";
  };
  auto vars = [&](const char* tag, const std::vector<DataPortInfo>& data) {
    if (data.empty()) return;
    os << "    <" << tag << ">\n";
    for (const auto& d : data) {
      os << "      <VarDeclaration Name=\"" << xml_escape(d.name) << "\" Type=\""
         << xml_escape(d.type->name()) << "\"";
      if (!d.initial.empty()) os << " InitialValue=\"" << xml_escape(d.initial) << "\"";
      os << "/>\n";
    }
    os << "    </" << tag << ">\n";
  };
  os << "  <InterfaceList>\n";
  // Adapter ports are written as Plugs/Sockets, not as their flattened events and data.
  auto not_adapter = [&](const std::string& n) {
    const auto dot = n.find('.');
    return dot == std::string::npos;
  };
  BlockInterface plain;
  for (const auto& e : iface.event_inputs)
    if (not_adapter(e.name)) plain.event_inputs.push_back(e);
  for (const auto& e : iface.event_outputs)
    if (not_adapter(e.name)) plain.event_outputs.push_back(e);
  events("EventInputs", plain.event_inputs, iface.data_inputs);
  events("EventOutputs", plain.event_outputs, iface.data_outputs);
  std::vector<DataPortInfo> ins, outs;
  for (const auto& d : iface.data_inputs)
    if (not_adapter(d.name)) ins.push_back(d);
  for (const auto& d : iface.data_outputs)
    if (not_adapter(d.name)) outs.push_back(d);
  vars("InputVars", ins);
  vars("OutputVars", outs);
  auto adapters = [&](const char* tag, const std::vector<AdapterPortInfo>& a) {
    if (a.empty()) return;
    os << "    <" << tag << ">\n";
    for (const auto& p : a) {
      os << "      <AdapterDeclaration Name=\"" << xml_escape(p.name) << "\" Type=\""
         << xml_escape(p.adapter_type) << "\"/>\n";
    }
    os << "    </" << tag << ">\n";
  };
  adapters("Plugs", iface.plugs);
  adapters("Sockets", iface.sockets);
  os << "  </InterfaceList>\n";
}

}  // namespace

std::string fbt_text(const std::string& name, const std::string& comment,
                     const BlockInterface& iface, const std::string& service) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<FBType Name=\"" << xml_escape(name)
     << "\" Comment=\"" << xml_escape(comment) << "\">\n  <Identification Standard=\"61499-2\"/>\n"
     << "  <VersionInfo Organization=\"jointblocks\" Version=\"1.0\" Author=\"jb types "
        "--export\"/>\n";
  write_interface(os, iface);
  os << service << "</FBType>\n";
  return os.str();
}

std::string array_dtp_text(const DataType& t, const std::string& comment) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<DataType Name=\"" << xml_escape(t.name())
     << "\" Comment=\"" << xml_escape(comment)
     << "\">\n  <Identification Standard=\"61499-2\"/>\n  <ArrayType BaseType=\""
     << xml_escape(t.element()->name()) << "\">\n"
     << "    <Subrange LowerLimit=\"" << t.lower_bound() << "\" UpperLimit=\""
     << t.lower_bound() + t.length() - 1 << "\"/>\n  </ArrayType>\n</DataType>\n";
  return os.str();
}

}  // namespace jb::rt
