// Development aid: plans a square and prints the report.
#include <iostream>

#include "compiler/planning/plan.hpp"
#include "planning_shapes.hpp"
#include "planning_test_robot.hpp"

int main(int argc, char** argv) {
  using namespace scara::compiler;
  PlanOptions o;
  for (int i = 1; i + 1 < argc; i += 2)
    if (auto e = set_plan_option(o, argv[i], argv[i + 1])) {
      std::cerr << e->describe() << "\n";
      return 2;
    }
  std::vector<scara::geometry::ShapeMm> shapes{testing::square(100, 150, 40), testing::square(180, 60, 20),
                                               testing::square(40, 200, 15)};
  shapes[0].holes.push_back(testing::square_ring(100, 150, 10, false));
  auto r = plan_program(testing::reference_robot(), shapes, o);
  if (!r) {
    std::cerr << r.error().describe() << "\n";
    return r.error().exit_code();
  }
  std::cout << r->report.text;
  return 0;
}
