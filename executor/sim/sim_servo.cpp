#include "executor/sim/sim_servo.hpp"

#include "robot/servo_conversion.hpp"

namespace scara::executor {

std::vector<SimServoSpec> sim_servos_for(const robot::RobotDescription& robot) {
  std::vector<SimServoSpec> servos;
  for (const robot::JointDescription& joint : robot.joints) {
    SimServoSpec spec;
    spec.id = static_cast<std::uint8_t>(joint.servo.id);
    spec.model = joint.servo.model;
    spec.multi_turn = joint.servo.mode == robot::ServoMode::multi_turn;
    spec.initial_position_tick = static_cast<std::int32_t>(robot::joint_to_tick(joint, 0.0).tick);
    servos.push_back(spec);
  }
  return servos;
}

bool drops_reply(const SimFaults& faults, double t_s, std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  return t_s >= faults.rates_from_s && faults.drop_rate > 0 && uniform(random) < faults.drop_rate;
}

void corrupt_reply(std::vector<std::uint8_t>& bytes, std::size_t first, const SimFaults& faults, double t_s,
                   std::mt19937_64& random) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (t_s < faults.rates_from_s || faults.corrupt_rate <= 0 || !(uniform(random) < faults.corrupt_rate)) return;
  std::uniform_int_distribution<std::size_t> pick(first, bytes.size() - 1);
  bytes[pick(random)] ^= 0x5A;
}

}  // namespace scara::executor
