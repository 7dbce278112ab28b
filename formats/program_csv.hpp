#pragma once
// A sampled program as CSV for plotting and spreadsheets (the columns of JPROG, degrees for angles).
#include <string>
#include <string_view>

#include "robot/program.hpp"

namespace scara::formats {

inline constexpr std::string_view kProgramCsvHeader =
    "t_s,pen,d1_mm,theta2_deg,theta3_deg,theta4_deg,goal1,goal2,goal3,goal4,speed1,speed2,speed3,speed4";

//! The header line, then one line per sample; pen 1 = drawing. C locale, '\n' endings.
std::string program_csv(const robot::SampledProgram& program);

}  // namespace scara::formats
