// A basic or simple FB type checked once (states, transitions, actions, a loop of always-true
// transitions), and the types generic ports take when nothing else types them.
#include "fb_type.hpp"

#include <functional>
#include <map>
#include <optional>

namespace jb::st {

Result<bool> check_type(const StType& type) {
  auto expanded = with_adapter_ports(type);
  if (!expanded) return expanded.error();
  StType t = type;
  t.interface = std::move(*expanded);
  const FbBody& b = *t.body;
  for (const auto& a : b.algorithms)
    if (a.language != "ST")
      return Error{located(a.where, "algorithm " + a.name + " is in " + a.language +
                                        ": only Structured Text runs here")};
  auto algorithm = [&](const std::string& n) {
    return std::any_of(b.algorithms.begin(), b.algorithms.end(),
                       [&](const FbBody::Algorithm& a) { return upper(a.name) == upper(n); });
  };
  if (b.simple) {
    for (const auto& e : t.interface.event_inputs)
      if (!algorithm(e.name))
        return Error{t.file + ": " + t.name + ": the simple FB has no algorithm for its event " +
                     e.name};
    return true;
  }
  if (b.states.empty()) return Error{t.file + ": " + t.name + ": the ECC has no state"};
  std::map<std::string, int> index;
  for (std::size_t k = 0; k < b.states.size(); ++k) {
    if (!index.emplace(b.states[k].name, static_cast<int>(k)).second)
      return Error{located(b.states[k].where, "state '" + b.states[k].name + "' twice")};
    for (const auto& a : b.states[k].actions) {
      if (!a.algorithm.empty() && !algorithm(a.algorithm))
        return Error{located(b.states[k].where, "state '" + b.states[k].name + "': no algorithm '" +
                                                    a.algorithm + "'")};
      if (!a.output.empty() && find_name(t.interface.event_outputs, a.output) < 0)
        return Error{located(b.states[k].where, "state '" + b.states[k].name +
                                                    "': no event output '" + a.output + "'")};
    }
  }
  // Always-true transitions (no event, no guard) must not close a loop: it would never end.
  std::vector<std::vector<int>> always(b.states.size());
  for (const auto& tr : b.transitions) {
    for (const std::string* s : {&tr.source, &tr.destination})
      if (!index.count(*s)) return Error{located(tr.where, "no state '" + *s + "'")};
    const SplitCondition c = split(tr.condition, t.interface);
    if (c.event.empty() && c.guard.empty())
      always[static_cast<std::size_t>(index[tr.source])].push_back(index[tr.destination]);
  }
  std::vector<int> mark(b.states.size(), 0);  // 0 new, 1 on the path, 2 done
  std::vector<int> path;
  std::function<std::optional<std::string>(int)> visit = [&](int s) -> std::optional<std::string> {
    mark[static_cast<std::size_t>(s)] = 1;
    path.push_back(s);
    for (int d : always[static_cast<std::size_t>(s)]) {
      if (mark[static_cast<std::size_t>(d)] == 1) {
        std::string loop;
        auto from = std::find(path.begin(), path.end(), d);
        for (auto it = from; it != path.end(); ++it)
          loop += b.states[static_cast<std::size_t>(*it)].name + " -> ";
        return loop + b.states[static_cast<std::size_t>(d)].name;
      }
      if (mark[static_cast<std::size_t>(d)] == 0)
        if (auto l = visit(d)) return l;
    }
    path.pop_back();
    mark[static_cast<std::size_t>(s)] = 2;
    return std::nullopt;
  };
  for (std::size_t s = 0; s < b.states.size(); ++s)
    if (mark[s] == 0)
      if (auto l = visit(static_cast<int>(s)))
        return Error{t.file + ": " + t.name + ": the ECC's transitions " + *l +
                     " are always true: a loop that never ends"};
  return true;
}

const rt::DataType& generic_default(const rt::DataType& cls) {
  const std::string n = upper(cls.name());
  const char* pick = "LINT";
  if (n == "ANY_REAL")
    pick = "LREAL";
  else if (n == "ANY_UNSIGNED")
    pick = "ULINT";
  else if (n == "ANY_BIT")
    pick = "LWORD";
  else if (n == "ANY_STRING" || n == "ANY_CHARS")
    pick = "STRING";
  else if (n == "ANY_CHAR")
    pick = "CHAR";
  else if (n == "ANY_DURATION")
    pick = "TIME";
  else if (n == "ANY_DATE")
    pick = "DATE_AND_TIME";
  const rt::DataType* t = rt::find_builtin_type(pick);
  return t && cls.accepts(*t) ? *t : *rt::find_builtin_type("LINT");
}

const rt::DataType* literal_type(const std::string& literal, const rt::DataType& cls,
                                 bool integers) {
  const std::string v = upper(trim(literal));
  const char* pick = nullptr;
  if (v.empty()) return nullptr;
  // A typed literal says its type, as IEC 61131-3 writes it (INT#5, T#1s, D#2024-01-31): what the
  // 4diac IDE 3 sends for an input of a generic type, so that FORTE knows the type.
  if (const auto hash = v.find('#'); hash != std::string::npos && hash > 0) {
    static const std::pair<const char*, const char*> kShort[] = {{"T", "TIME"},
                                                                 {"LT", "LTIME"},
                                                                 {"D", "DATE"},
                                                                 {"LD", "LDATE"},
                                                                 {"TOD", "TOD"},
                                                                 {"LTOD", "LTOD"},
                                                                 {"DT", "DT"},
                                                                 {"LDT", "LDT"},
                                                                 {"TIME_OF_DAY", "TOD"},
                                                                 {"DATE_AND_TIME", "DT"},
                                                                 {"LTIME_OF_DAY", "LTOD"},
                                                                 {"LDATE_AND_TIME", "LDT"}};
    std::string name = v.substr(0, hash);
    for (const auto& [a, full] : kShort) {
      if (name == a) name = full;
    }
    if (const rt::DataType* t = rt::find_builtin_type(name); t && t->is_elementary())
      return cls.accepts(*t) ? t : nullptr;
  }
  if (v == "TRUE" || v == "FALSE")
    pick = "BOOL";
  else if (v.front() == '\'')
    pick = "STRING";
  else if (v.front() == '"')
    pick = "WSTRING";
  else if (v.rfind("T#", 0) == 0 || v.rfind("TIME#", 0) == 0 || v.rfind("LT#", 0) == 0)
    pick = "TIME";
  else if (v.find('#') == std::string::npos && v.find_first_of(".E") != std::string::npos)
    pick = "LREAL";
  if (!pick && !integers) return nullptr;
  const rt::DataType* t = pick ? rt::find_builtin_type(pick) : &generic_default(cls);
  if (t && !pick && !t->is_integer() && !t->is_numeric()) t = rt::find_builtin_type("LINT");
  return t && cls.accepts(*t) ? t : nullptr;
}

}  // namespace jb::st
