#include "formats/program_csv.hpp"


#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::formats {

std::string program_csv(const robot::SampledProgram& program) {
  std::string out(kProgramCsvHeader);
  out += '\n';
  for (const auto& s : program.samples) {
    out += concat(format_fixed(s.t_s, 6), s.pen_down ? ",1," : ",0,", format_fixed(s.q.d1_mm, 7));
    for (double rad : {s.q.theta2_rad, s.q.theta3_rad, s.q.theta4_rad}) {
      out += ',';
      out += format_fixed(robot::rad_to_deg(rad), 7);
    }
    for (auto tick : s.goal_tick) {
      out += ',';
      out += std::to_string(tick);
    }
    for (auto speed : s.moving_speed) {
      out += ',';
      out += std::to_string(speed);
    }
    out += '\n';
  }
  return out;
}

}  // namespace scara::formats
