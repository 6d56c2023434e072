// What the ST block (st_block.cpp) and the check of a basic or simple FB type (fb_type.cpp) share:
// names compared as IEC identifiers are, a transition's condition split into event and guard, the
// interface with its plugs' and sockets' ports, and generic classes compared. Private to the
// engine.
#pragma once

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "jointblocks/runtime/network.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::st {

inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

inline std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

inline int find_name(const std::vector<rt::EventPortInfo>& ports, const std::string& name) {
  for (std::size_t k = 0; k < ports.size(); ++k)
    if (upper(ports[k].name) == upper(name)) return static_cast<int>(k);
  return -1;
}

inline std::string located(const rt::SourceLocation& w, const std::string& what) {
  return w.file + ":" + std::to_string(w.line) + ": " + what;
}

/// Whether every type generic class `inner` takes, `outer` takes too (ANY_INT within ANY_NUM).
inline bool class_within(const rt::DataType& inner, const rt::DataType& outer) {
  for (const rt::DataType* t : rt::builtin_types())
    if (t->is_elementary() && !t->is_any() && inner.accepts(*t) && !outer.accepts(*t)) return false;
  return true;
}

/// A transition's condition split: its event (empty: none) and its guard (empty: none; "1" is
/// none).
struct SplitCondition {
  std::string event, guard;
};
inline SplitCondition split(const std::string& condition, const rt::BlockInterface& iface) {
  const std::string c = trim(condition);
  // A guard alone, as the IDE writes it when the transition waits for no event: "[K = 0]".
  if (c.size() >= 2 && c.front() == '[' && c.back() == ']')
    return {{}, trim(c.substr(1, c.size() - 2))};
  const auto open = c.find('[');
  if (open != std::string::npos && c.back() == ']') {
    const std::string head = trim(c.substr(0, open));
    if (find_name(iface.event_inputs, head) >= 0)
      return {head, trim(c.substr(open + 1, c.size() - open - 2))};
  }
  if (find_name(iface.event_inputs, c) >= 0) return {c, {}};
  // The older files' form, `EI&guard` (FORTE's own E_PERMIT: "EI&PERMIT"): an event input, then
  // '&' and the guard. Names are unique in an interface, so a leading event name is the event.
  if (const auto amp = c.find('&'); amp != std::string::npos) {
    const std::string head = trim(c.substr(0, amp));
    if (find_name(iface.event_inputs, head) >= 0) return {head, trim(c.substr(amp + 1))};
  }
  if (c == "1" || upper(c) == "TRUE") return {};
  return {{}, c};
}

/// The interface with its plugs' and sockets' ports added as "Name.Port": the names its ECC
/// and algorithms use (`ATimeOut.START`, `ATimeOut.DT`) and connections reach.
inline Result<rt::BlockInterface> with_adapter_ports(const StType& t) {
  rt::BlockInterface iface = t.interface;
  std::size_t k = 0;
  for (const auto* list : {&t.interface.plugs, &t.interface.sockets}) {
    for (const rt::AdapterPortInfo& a : *list) {
      if (k >= t.adapters.size() || !t.adapters[k] ||
          upper(t.adapters[k]->name) != upper(a.adapter_type))
        return Error{t.file + ": " + t.name + ": " + (a.plug ? "plug " : "socket ") + a.name +
                     ": its adapter type " + a.adapter_type + " is not known"};
      rt::add_adapter_ports(iface, a, *t.adapters[k++]);
    }
  }
  return iface;
}

}  // namespace jb::st
