// A FORTE boot file (.fboot: one management request a line, CREATE / WRITE / START) read into a
// SystemSpec.
#include "jointblocks/runtime/management_request.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "parser.hpp"

#include <fstream>
#include <tuple>

namespace jb::rt {

using namespace xml;

Result<SystemSpec> load_boot_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open the file"};
  SystemSpec sys;
  sys.file = path;
  sys.name = path.stem().string();
  DeviceSpec dev;
  dev.name = path.stem().string();
  dev.where = SourceLocation{path.string(), 0, "device"};
  std::string line;
  int line_no = 0;
  auto find_resource = [&](const std::string& name) -> ResourceSpec* {
    for (auto& r : dev.resources) {
      if (r.name == name) return &r;
    }
    return nullptr;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto semi = line.find(';');
    const std::string at = path.string() + ":" + std::to_string(line_no);
    if (semi == std::string::npos) return Error{at + ": expected 'destination;<Request ...>'"};
    const std::string dest = line.substr(0, semi);
    const ParsedRequest parsed = parse_request(std::string_view(line).substr(semi + 1));
    if (parsed.error != MgmReason::Ready)
      return Error{at + ": " + parsed.message + " (" + reason_text(parsed.error) + ")"};
    const MgmRequest& req = parsed.request;
    const SourceLocation where{path.string(), line_no, "Request " + req.id};
    if (req.action == MgmAction::Start) continue;  // everything starts together once built
    if (dest.empty() && req.action == MgmAction::Write && req.object == MgmObject::Connection) {
      // A resource's parameter (RES.PARAM), as the IDE writes one after the resource's CREATE.
      const auto dot = req.destination.find('.');
      ResourceSpec* res =
          dot == std::string::npos ? nullptr : find_resource(req.destination.substr(0, dot));
      if (!res)
        return Error{where.str() + ": no resource for the parameter '" + req.destination + "'"};
      res->parameters.push_back(ParameterSpec{req.destination.substr(dot + 1), req.source, where});
      continue;
    }
    if (dest.empty()) {
      if (req.action != MgmAction::Create || req.object != MgmObject::FB)
        return Error{where.str() +
                     ": the device takes only CREATE FB (a resource) and WRITE of a "
                     "resource's parameter"};
      ResourceSpec r;
      r.name = req.name;
      r.type = req.type;
      r.where = where;
      if (r.name.empty()) return Error{where.str() + ": missing attribute Name"};
      if (find_resource(r.name))
        return Error{where.str() + ": a second resource named '" + r.name + "'"};
      if (r.type == "EMB_RES")
        r.network.blocks.push_back(BlockSpec{"START", "E_RESTART", {}, where, {}});
      dev.resources.push_back(std::move(r));
      continue;
    }
    ResourceSpec* res = find_resource(dest);
    if (!res) return Error{where.str() + ": no resource named '" + dest + "' (create it first)"};
    if (req.action == MgmAction::Create && req.object == MgmObject::FB) {
      BlockSpec b{req.name, req.type, {}, where, {}};
      if (b.name.empty() || b.type.empty()) return Error{where.str() + ": FB needs Name and Type"};
      res->network.blocks.push_back(std::move(b));
    } else if (req.action == MgmAction::Create && req.object == MgmObject::Connection) {
      res->network.connections.push_back(
          ConnectionSpec{ConnectionKind::Auto, req.source, req.destination, where});
    } else if (req.action == MgmAction::Write && req.object == MgmObject::Connection) {
      // FB.PORT, the FB's name perhaps a subapplication's path (Sub.FB): the port is after the
      // last dot.
      const std::string& d = req.destination;
      const auto dot = d.rfind('.');
      if (dot == std::string::npos) return Error{where.str() + ": WRITE needs Destination FB.PORT"};
      bool found = false;
      for (auto& b : res->network.blocks) {
        if (b.name == d.substr(0, dot)) {
          b.parameters.push_back(ParameterSpec{d.substr(dot + 1), req.source, where});
          found = true;
        }
      }
      if (!found)
        return Error{where.str() + ": no block named '" + d.substr(0, dot) + "' in resource " +
                     dest};
    } else {
      return Error{where.str() +
                   ": this management command is not one a boot file runs here "
                   "(CREATE, WRITE, START are; `jb serve` takes the others)"};
    }
  }
  sys.devices.push_back(std::move(dev));
  return sys;
}

}  // namespace jb::rt
