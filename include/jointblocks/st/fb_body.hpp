// A basic or simple function block's body as its .fbt holds it: internal variables, algorithms
// in Structured Text, and (basic FBs) the execution control chart. The loader reads it; the ST
// engine's block (st_block.hpp) compiles and runs it.
#pragma once

#include <string>
#include <vector>

#include "jointblocks/runtime/network.hpp"

namespace jb::st {

struct FbBody {
  struct Var {
    std::string name;
    const rt::DataType* type = nullptr;
    std::string initial;  ///< its InitialValue literal (empty: the type's zero)
    rt::SourceLocation where;
  };
  struct Algorithm {
    std::string name;
    std::string text;             ///< the ST, as written (Text attribute or CDATA)
    std::string language = "ST";  ///< another (LD, FBD...): it loads, it does not run
    rt::SourceLocation where;
  };
  struct Action {
    std::string algorithm;  ///< empty: none
    std::string output;     ///< an event output, empty: none
  };
  struct State {
    std::string name;
    std::vector<Action> actions;
    rt::SourceLocation where;
  };
  struct Transition {
    std::string source, destination;
    std::string condition;  ///< "EI", "EI[guard]", "guard", "1"
    rt::SourceLocation where;
  };
  bool simple = false;  ///< a simple FB: each input event runs the algorithm of its name
  std::vector<Var> internals;
  std::vector<Algorithm> algorithms;
  std::vector<State> states;  ///< the first is the initial state
  std::vector<Transition> transitions;
};

}  // namespace jb::st
