#include "robot/scara_robot.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <numbers>
#include <string>
#include <vector>

#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace po = boost::program_options;
using namespace scara;
using namespace scara::robot;

namespace {

const char* kUsage =
    "usage:\n"
    "  scara-robot info ROBOT.yaml\n"
    "  scara-robot fk ROBOT.yaml D1_MM THETA2_DEG THETA3_DEG THETA4_DEG [--csv]\n"
    "  scara-robot ik ROBOT.yaml X_MM Y_MM Z_MM PHI_DEG [--elbow pos|neg] [--csv]\n"
    "\n"
    "Units: lengths and d1 in mm, angles in degrees, goalN in servo ticks.\n"
    "fk prints the tool pose (x, y, z in mm, phi in degrees about z) from joint values.\n"
    "ik prints the joint values and servo goal ticks for a tool pose on one elbow branch\n"
    "(pos: theta3 >= 0, the default; neg: theta3 <= 0). An unreachable pose exits "
    "with code 5 and the reason.\n"
    "--csv prints one header line and one line of values in full double precision.\n";

//! printf's text of one line (the %g and %-Ns columns scara-robot has always printed) of numbers
//! and short names: under 200 characters (the robot's name, of any length, is not printed here).
template <class... Args>
std::string printed(const char* format, Args... args) {
  std::array<char, 512> line{};
  const int size = std::snprintf(line.data(), line.size(), format, args...);
  return std::string(line.data(), static_cast<std::size_t>(std::clamp(size, 0, static_cast<int>(line.size()) - 1)));
}

struct UsageError {
  std::string message;
};

double number_argument(const std::string& text, const char* what) {
  if (const auto v = parse_number(text)) return *v;
  throw UsageError{std::string(what) + " must be a finite number, got '" + text + "'"};
}

int print_info(const RobotDescription& robot, std::ostream& out) {
  const Links& l = robot.links;
  out << "robot        " << robot.name << "\n";
  out << "fingerprint  " << robot.fingerprint << "\n";
  out << printed("links        l1 %g mm, l2 %g mm, l3 %g mm, l4 %g mm\n", l.l1_mm, l.l2_mm, l.l3_mm, l.l4_mm);
  out << printed("bus          %d bps\n", robot.bus.baud_rate);
  if (robot.pen) out << printed("pen          draw at d1 = %g mm, travel at %g mm\n", robot.pen->draw_z_mm, robot.pen->travel_z_mm);
  out << printed("\n%-7s %-10s %-20s %-12s %-14s %-10s %-7s %s\n", "joint", "type", "range", "velocity", "acceleration",
              "servo", "id", "ticks");
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const JointDescription& j = robot.joints[i];
    const bool prismatic = j.type == JointType::prismatic;
    const double s = prismatic ? 1.0 : kDegPerRad;
    const char* u = prismatic ? "mm" : "deg";
    char range[64], vel[32], acc[32], ticks[48];
    std::snprintf(range, sizeof range, "%g..%g %s", j.limits.min * s, j.limits.max * s, u);
    std::snprintf(vel, sizeof vel, "%g %s/s", j.limits.velocity * s, u);
    std::snprintf(acc, sizeof acc, "%g %s/s2", j.limits.acceleration * s, u);
    std::snprintf(ticks, sizeof ticks, "%lld..%lld", static_cast<long long>(joint_to_tick(j, j.limits.min).tick),
                  static_cast<long long>(joint_to_tick(j, j.limits.max).tick));
    std::string servo = std::string(j.servo.model->name) + (j.servo.mode == ServoMode::multi_turn ? " mt" : "");
    out << printed("%-7s %-10s %-20s %-12s %-14s %-10s %-7d %s\n", std::string(kJointNames[i]).c_str(),
                prismatic ? "prismatic" : "revolute", range, vel, acc, servo.c_str(), j.servo.id, ticks);
  }
  const ReachAnnulus wrist = wrist_reach_annulus(l);
  const ReachAnnulus tool = tool_reach_annulus(l);
  out << printed("\nreach (about axis 2 at x = %g mm, before joint limits)\n", l.l1_mm);
  out << printed("  wrist      %g..%g mm\n", wrist.inner_mm, wrist.outer_mm);
  out << printed("  tool point %g..%g mm with a free phi\n", tool.inner_mm, tool.outer_mm);
  return kExitOk;
}

int run_fk(const RobotDescription& robot, const std::vector<std::string>& args, bool csv, std::ostream& out,
           std::ostream& err) {
  if (args.size() != 4) throw UsageError{"fk needs D1_MM THETA2_DEG THETA3_DEG THETA4_DEG"};
  const JointVector q{number_argument(args[0], "D1_MM"), number_argument(args[1], "THETA2_DEG") * kRadPerDeg,
                      number_argument(args[2], "THETA3_DEG") * kRadPerDeg, number_argument(args[3], "THETA4_DEG") * kRadPerDeg};
  if (auto failure = check_joint_limits(robot, q))
    err << "scara-robot: warning: " << failure->describe() << "\n";
  const ToolPose p = forward_kinematics(robot.links, q);
  const double phi_deg = p.phi_rad * kDegPerRad;
  if (csv) {
    out << "x_mm,y_mm,z_mm,phi_deg\n"
              << format_shortest(p.x_mm) << ',' << format_shortest(p.y_mm) << ',' << format_shortest(p.z_mm) << ',' << format_shortest(phi_deg) << '\n';
  } else {
    out << printed("x %.6f mm  y %.6f mm  z %.6f mm  phi %.6f deg\n", p.x_mm, p.y_mm, p.z_mm, phi_deg);
  }
  return kExitOk;
}

int run_ik(const RobotDescription& robot, const std::vector<std::string>& args, const std::string& elbow_text,
           bool csv, std::ostream& out, std::ostream& err) {
  if (args.size() != 4) throw UsageError{"ik needs X_MM Y_MM Z_MM PHI_DEG"};
  Elbow elbow;
  if (elbow_text == "pos") elbow = Elbow::positive;
  else if (elbow_text == "neg") elbow = Elbow::negative;
  else throw UsageError{"--elbow must be pos or neg, got '" + elbow_text + "'"};
  const ToolPose pose{number_argument(args[0], "X_MM"), number_argument(args[1], "Y_MM"), number_argument(args[2], "Z_MM"),
                      number_argument(args[3], "PHI_DEG") * kRadPerDeg};
  auto q = inverse_kinematics(robot, pose, elbow);
  if (!q) {
    err << "scara-robot: unreachable: " << q.error().describe() << "\n";
    return kExitUnreachable;
  }
  const std::array<double, kJointCount> values = q->as_array();
  std::array<std::int64_t, kJointCount> goals{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const JointDescription& j = robot.joints[i];
    goals[i] = joint_to_tick(j, values[i]).tick;
    if (!servo_tick_range(j.servo).contains(goals[i])) {
      err << "scara-robot: unreachable: " << kJointNames[i] << " needs tick " << goals[i]
                << ", outside the servo's range\n";
      return kExitUnreachable;
    }
  }
  if (csv) {
    out << "d1_mm,theta2_deg,theta3_deg,theta4_deg,goal1,goal2,goal3,goal4\n"
              << format_shortest(q->d1_mm) << ',' << format_shortest(q->theta2_rad * kDegPerRad) << ',' << format_shortest(q->theta3_rad * kDegPerRad)
              << ',' << format_shortest(q->theta4_rad * kDegPerRad);
    for (std::int64_t g : goals) out << ',' << g;
    out << '\n';
  } else {
    out << printed("d1 %.6f mm  theta2 %.6f deg  theta3 %.6f deg  theta4 %.6f deg\n", q->d1_mm, q->theta2_rad * kDegPerRad,
                q->theta3_rad * kDegPerRad, q->theta4_rad * kDegPerRad);
    out << printed("goal ticks %lld %lld %lld %lld\n", static_cast<long long>(goals[0]), static_cast<long long>(goals[1]),
                static_cast<long long>(goals[2]), static_cast<long long>(goals[3]));
  }
  return kExitOk;
}

}  // namespace

namespace scara::robot {

int run_scara_robot(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-robot: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::options_description options("options");
    options.add_options()("help,h", "show this help")("csv", "print CSV with full precision")(
        "elbow", po::value<std::string>()->default_value("pos"), "ik elbow branch: pos (theta3 >= 0) or neg");
    po::options_description hidden;
    hidden.add_options()("args", po::value<std::vector<std::string>>(), "");
    po::options_description all;
    all.add(options).add(hidden);
    po::positional_options_description positional;
    positional.add("args", -1);
    po::variables_map vm;
    // Long options only, so that negative numbers such as -150 stay positional.
    const int style = po::command_line_style::unix_style ^ po::command_line_style::allow_short;
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      out << kUsage << "\n" << options;
      return kExitOk;
    }
    std::vector<std::string> args = vm.count("args") ? vm["args"].as<std::vector<std::string>>() : std::vector<std::string>{};
    if (args.size() < 2) throw UsageError{"expected a command and a robot description"};
    const std::string command = args[0];
    if (command != "info" && command != "fk" && command != "ik") throw UsageError{"unknown command '" + command + "'"};
    auto robot = load_robot_description(args[1]);
    if (!robot) {
      err << "scara-robot: " << robot.error().describe() << "\n";
      return kExitBadInput;
    }
    const std::vector<std::string> rest(args.begin() + 2, args.end());
    if (command == "info") {
      if (!rest.empty()) throw UsageError{"info takes only the robot description"};
      return print_info(*robot, out);
    }
    if (command == "fk") return run_fk(*robot, rest, vm.count("csv") > 0, out, err);
    return run_ik(*robot, rest, vm["elbow"].as<std::string>(), vm.count("csv") > 0, out, err);
  } catch (const UsageError& e) {
    err << "scara-robot: " << e.message << "\n" << kUsage;
    return kExitUsage;
  } catch (const po::error& e) {
    err << "scara-robot: " << e.what() << "\n" << kUsage;
    return kExitUsage;
  }
}

}  // namespace scara::robot
