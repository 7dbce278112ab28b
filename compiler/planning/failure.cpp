#include <sstream>

#include "compiler/planning/plan.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {

std::string PlanFailure::describe() const {
  std::ostringstream out;
  if (ring >= 0) {
    out << "ring " << ring;
    if (point >= 0) out << ", point " << point;
    out << " (" << scara::format_fixed(x_mm, 3) << ", " << scara::format_fixed(y_mm, 3) << ") mm: ";
  } else if (violation) {
    out << "travel at (" << scara::format_fixed(x_mm, 3) << ", " << scara::format_fixed(y_mm, 3) << ") mm: ";
  }
  if (ik) out << ik->describe() << (message.empty() ? "" : "; ");
  if (violation) out << violation->describe() << (message.empty() ? "" : "; ");
  out << message;
  return out.str();
}

}  // namespace scara::compiler
