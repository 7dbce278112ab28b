#pragma once
// The failure of every option setter (set_plan_option, set_vision_option): which key, and why.
#include <string>

namespace scara::compiler {

//! A bad option key or value: "phi: 'abc' is not a number or 'auto'".
struct OptionError {
  std::string key;
  std::string message;
  std::string describe() const { return key + ": " + message; }
};

}  // namespace scara::compiler
