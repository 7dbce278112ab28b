// End-to-end path error of a compiled program (benchmark aid, not a test): the forward
// kinematics of every pen-down sample's goal ticks (and of its planned joints) against the
// true outline, as the distance to the nearest edge of any true ring.
//   planning_program_path_error ROBOT.yaml PROGRAM.jprog TRUTH.csv
// TRUTH.csv: ring,role,x_mm,y_mm (the format of samples/photos/*.truth.csv).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "compiler/planning/draw_path.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

using namespace scara;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s ROBOT.yaml PROGRAM.jprog TRUTH.csv\n", argv[0]);
    return 2;
  }
  auto robot = robot::load_robot_description(argv[1]);
  if (!robot) return std::fprintf(stderr, "%s\n", robot.error().describe().c_str()), 3;
  auto program = formats::load_jprog(argv[2]);
  if (!program) return std::fprintf(stderr, "%s\n", program.error().describe().c_str()), 3;
  std::ifstream truth_file(argv[3]);
  std::map<int, std::vector<geometry::PointMm>> truth;
  std::string line;
  std::getline(truth_file, line);  // header
  while (std::getline(truth_file, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream in(line);
    int ring = 0;
    std::string role;
    double x = 0, y = 0;
    if (in >> ring >> role >> x >> y) truth[ring].push_back({x, y});
  }
  if (truth.empty()) return std::fprintf(stderr, "%s: no truth points\n", argv[3]), 3;
  auto distance = [&](double x, double y) {
    double best = 1e300;
    for (const auto& [ring, pts] : truth) best = std::min(best, compiler::distance_to_ring_mm(pts, {x, y}));
    return best;
  };
  double sq_tick = 0, max_tick = 0, sq_plan = 0, max_plan = 0;
  std::size_t n = 0;
  for (const robot::ProgramSample& s : program->body.samples) {
    if (!s.pen_down) continue;
    std::array<double, 4> a{};
    for (std::size_t j = 0; j < 4; ++j) a[j] = robot::tick_to_joint(robot->joints[j], s.goal_tick[j]);
    const robot::ToolPose t = robot::forward_kinematics(robot->links, robot::JointVector::from_array(a));
    const robot::ToolPose p = robot::forward_kinematics(robot->links, s.q);
    const double dt = distance(t.x_mm, t.y_mm), dp = distance(p.x_mm, p.y_mm);
    sq_tick += dt * dt, max_tick = std::max(max_tick, dt);
    sq_plan += dp * dp, max_plan = std::max(max_plan, dp);
    ++n;
  }
  if (n == 0) return std::fprintf(stderr, "no pen-down samples\n"), 3;
  std::printf("pen_down_samples %zu\nticks_vs_truth_mm rms %.4f max %.4f\nplanned_vs_truth_mm rms %.4f max %.4f\n", n,
              std::sqrt(sq_tick / static_cast<double>(n)), max_tick, std::sqrt(sq_plan / static_cast<double>(n)), max_plan);
  return 0;
}
