// Management requests read with tinyxml2 (management_request.hpp), after the one repair the
// IDE's text needs: a `&` that starts no entity becomes `&amp;`.
#include "jointblocks/runtime/management_request.hpp"

#include <tinyxml2.h>

#include "jointblocks/common/xml_escape.hpp"

#include <array>
#include <cstring>
#include <utility>

namespace jb::rt {

namespace {

constexpr std::array<const char*, 13> kReasons = {"RDY",
                                                  "BAD_PARAMS",
                                                  "LOCAL_TERMINATION",
                                                  "SYSTEM_TERMINATION",
                                                  "NOT_READY",
                                                  "UNSUPPORTED_CMD",
                                                  "UNSUPPORTED_TYPE",
                                                  "NO_SUCH_OBJECT",
                                                  "INVALID_OBJECT",
                                                  "INVALID_OPERATION",
                                                  "INVALID_STATE",
                                                  "OVERFLOW",
                                                  "INVALID_DST"};

constexpr std::array<std::pair<const char*, MgmAction>, 9> kActions = {{
    {"CREATE", MgmAction::Create},
    {"DELETE", MgmAction::Delete},
    {"START", MgmAction::Start},
    {"STOP", MgmAction::Stop},
    {"KILL", MgmAction::Kill},
    {"RESET", MgmAction::Reset},
    {"READ", MgmAction::Read},
    {"WRITE", MgmAction::Write},
    {"QUERY", MgmAction::Query},
}};

/// `&` that begins none of XML's five entities or a character reference, as `&amp;`.
std::string repair_ampersands(std::string_view xml) {
  std::string out;
  out.reserve(xml.size());
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] != '&') {
      out += xml[i];
      continue;
    }
    const std::string_view rest = xml.substr(i + 1);
    bool entity = rest.starts_with('#');
    for (const char* e : {"amp;", "lt;", "gt;", "quot;", "apos;"})
      entity = entity || rest.starts_with(e);
    out += entity ? "&" : "&amp;";
  }
  return out;
}

std::string attribute(const tinyxml2::XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

ParsedRequest refuse(ParsedRequest p, MgmReason reason, std::string message) {
  p.error = reason;
  p.message = std::move(message);
  return p;
}

}  // namespace

const char* reason_text(MgmReason reason) {
  return kReasons[static_cast<std::size_t>(reason)];
}

ParsedRequest parse_request(std::string_view xml) {
  ParsedRequest p;
  const std::string text = repair_ampersands(xml);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement())
    return refuse(p, MgmReason::UnsupportedCmd, "not an XML element");
  const tinyxml2::XMLElement* req = doc.RootElement();
  if (std::strcmp(req->Name(), "Request") != 0 || !req->Attribute("ID"))
    return refuse(p, MgmReason::UnsupportedCmd, "not a <Request ID=\"..\">");
  p.request.id = attribute(req, "ID");
  const std::string action = attribute(req, "Action");
  bool known = false;
  for (const auto& [name, a] : kActions) {
    if (action == name) {
      p.request.action = a;
      known = true;
    }
  }
  if (!known) return refuse(p, MgmReason::UnsupportedCmd, "unknown Action '" + action + "'");
  const tinyxml2::XMLElement* child = req->FirstChildElement();
  if (!child) {
    // START, STOP, KILL and RESET of the destination itself.
    const MgmAction a = p.request.action;
    if (a == MgmAction::Start || a == MgmAction::Stop || a == MgmAction::Kill ||
        a == MgmAction::Reset)
      return p;
    return refuse(p, MgmReason::InvalidObject, action + " names nothing to act on");
  }
  const std::string kind = child->Name();
  MgmRequest& r = p.request;
  if (kind == "FB") {
    r.object = MgmObject::FB;
    r.name = attribute(child, "Name");
    r.type = attribute(child, "Type");
  } else if (kind == "Connection" || kind == "Watch") {
    r.object = kind == "Watch" ? MgmObject::Watch : MgmObject::Connection;
    r.source = attribute(child, "Source");
    r.destination = attribute(child, "Destination");
    const std::string force = attribute(child, "force");
    if (force == "true") r.force = true;
    if (force == "false") r.force = false;
  } else if (kind == "Watches") {
    r.object = MgmObject::Watches;
  } else if (kind == "FBType" || kind == "AdapterType" || kind == "DataType") {
    r.object = kind == "FBType"        ? MgmObject::FBType
               : kind == "AdapterType" ? MgmObject::AdapterType
                                       : MgmObject::DataType;
    r.name = attribute(child, "Name");
  } else {
    return refuse(p, MgmReason::InvalidObject, "unknown element <" + kind + ">");
  }
  return p;
}

std::string short_response(std::string_view id, MgmReason reason) {
  std::string out = "<Response ID=\"";
  out += xml_escape(id);  // as it came, entities and all
  out += '"';
  if (reason != MgmReason::Ready) {
    out += " Reason=\"";
    out += reason_text(reason);
    out += '"';
  }
  out += " />";
  return out;
}

std::string long_response(std::string_view id, std::string_view body) {
  std::string out = "<Response ID=\"";
  out += xml_escape(id);
  out += "\">\n";
  out += body;
  out += "\n</Response>";
  return out;
}

}  // namespace jb::rt
