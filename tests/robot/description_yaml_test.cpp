#include "robot/description_yaml.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_robot.hpp"
#include "robot/units.hpp"

namespace scara::robot {
namespace {

constexpr double kDeg = robot::kRadPerDeg;

std::string sample_text() {
  std::ifstream in(testing::reference_robot_path());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test text not found: " + from);
  return text.replace(at, from.size(), to);
}

DescriptionError error_of(const std::string& text) {
  auto r = parse_robot_description(text, "robot.yaml");
  if (r) throw std::runtime_error("expected a parse error");
  return r.error();
}

TEST(RobotDescription, ReferenceRobotValues) {
  const RobotDescription& r = testing::reference_robot();
  EXPECT_EQ(r.name, "reference-scara");
  EXPECT_DOUBLE_EQ(r.links.l1_mm, 30);
  EXPECT_DOUBLE_EQ(r.links.l2_mm, 130);
  EXPECT_DOUBLE_EQ(r.links.l3_mm, 110);
  EXPECT_DOUBLE_EQ(r.links.l4_mm, 30);
  const JointDescription& d1 = r.joint(JointId::d1);
  EXPECT_EQ(d1.type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(d1.lead_mm_per_rev, 5);
  EXPECT_DOUBLE_EQ(d1.limits.max, 30);
  EXPECT_DOUBLE_EQ(d1.limits.velocity, 4);
  EXPECT_EQ(d1.servo.mode, ServoMode::multi_turn);
  EXPECT_EQ(d1.servo.model->name, "MX-28");
  const JointDescription& t4 = r.joint(JointId::theta4);
  EXPECT_NEAR(t4.limits.min, -145 * kDeg, 1e-15);
  EXPECT_NEAR(t4.limits.acceleration, 600 * kDeg, 1e-12);
  EXPECT_EQ(t4.servo.model->name, "AX-12A");
  EXPECT_EQ(t4.servo.id, 4);
  EXPECT_EQ(t4.servo.zero_tick, 512);
  EXPECT_EQ(r.bus.baud_rate, 1000000);
  EXPECT_FALSE(r.pen);
  EXPECT_EQ(r.fingerprint.size(), 64u);
}

TEST(RobotDescription, FingerprintIgnoresOrderWhitespaceAndComments) {
  const std::string base = sample_text();
  const std::string fp = testing::reference_robot().fingerprint;
  std::string reordered = replaced(base, "links: {l1_mm: 30, l2_mm: 130, l3_mm: 110, l4_mm: 30}",
                                   "links:   # lengths\n  l4_mm: 30\n  l3_mm: 110.0\n  l2_mm: 130\n  l1_mm: 3e1\n");
  reordered = "# another comment\n" + reordered;
  auto r = parse_robot_description(reordered, "x");
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->fingerprint, fp);
  // Writing a default explicitly does not change what the arm is.
  auto with_default = parse_robot_description(base + "bus: {baud_rate: 1000000}\n", "x");
  ASSERT_TRUE(with_default);
  EXPECT_EQ(with_default->fingerprint, fp);
  // Any value change does.
  auto changed = parse_robot_description(replaced(base, "l4_mm: 30", "l4_mm: 31"), "x");
  ASSERT_TRUE(changed);
  EXPECT_NE(changed->fingerprint, fp);
  auto renamed = parse_robot_description(replaced(base, "reference-scara", "other-arm"), "x");
  ASSERT_TRUE(renamed);
  EXPECT_NE(renamed->fingerprint, fp);
}

TEST(RobotDescription, OptionalPenAndFollowingError) {
  std::string text = sample_text() + "pen: {draw_z_mm: 2, travel_z_mm: 12}\n";
  text = replaced(text, "velocity_deg_s: 120, acceleration_deg_s2: 600}",
                  "velocity_deg_s: 120, acceleration_deg_s2: 600, following_error_deg: 8}");
  auto r = parse_robot_description(text, "x");
  ASSERT_TRUE(r) << r.error().describe();
  ASSERT_TRUE(r->pen);
  EXPECT_DOUBLE_EQ(r->pen->travel_z_mm, 12);
  EXPECT_NEAR(r->joint(JointId::theta4).limits.following_error, 8 * kDeg, 1e-15);
  EXPECT_NEAR(r->joint(JointId::theta3).limits.following_error, 5 * kDeg, 1e-15);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;      // expected key path in the error
  const char* message;  // expected fragment of the message
  int line;             // expected line, 0 = do not check
};

class BadDescription : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadDescription, IsRefusedNamingTheKey) {
  const BadCase& c = GetParam();
  const DescriptionError e = error_of(replaced(sample_text(), c.from, c.to));
  EXPECT_EQ(e.key, c.key) << e.describe();
  EXPECT_NE(e.message.find(c.message), std::string::npos) << e.describe();
  if (c.line) {
    EXPECT_EQ(e.line, c.line) << e.describe();
  }
  EXPECT_NE(e.describe().find("robot.yaml:"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadDescription,
    ::testing::Values(
        BadCase{"missing_key", "l4_mm: 30}", "}", "links.l4_mm", "missing key", 4},
        BadCase{"unknown_key", "l4_mm: 30}", "l4_mm: 30, l5_mm: 3}", "links.l5_mm", "unknown key", 4},
        BadCase{"unknown_top_key", "name: reference-scara", "name: reference-scara\ncolour: red", "colour", "unknown key", 4},
        BadCase{"duplicate_key", "l4_mm: 30}", "l4_mm: 30, l1_mm: 30}", "links.l1_mm", "twice", 4},
        BadCase{"string_for_number", "l2_mm: 130", "l2_mm: long", "links.l2_mm", "must be a number", 4},
        BadCase{"quoted_number", "l2_mm: 130", "l2_mm: \"130\"", "links.l2_mm", "quoted", 4},
        BadCase{"list_for_number", "l2_mm: 130", "l2_mm: [130]", "links.l2_mm", "must be a number", 4},
        BadCase{"nan", "l3_mm: 110", "l3_mm: .nan", "links.l3_mm", "must be a number", 4},
        BadCase{"nan_word", "l3_mm: 110", "l3_mm: nan", "links.l3_mm", "finite", 4},
        BadCase{"infinite", "velocity_mm_s: 4", "velocity_mm_s: inf", "joints.d1.limits.velocity_mm_s", "finite", 0},
        BadCase{"negative_length", "l1_mm: 30", "l1_mm: -30", "links.l1_mm", "negative", 4},
        BadCase{"zero_link", "l3_mm: 110", "l3_mm: 0", "links.l3_mm", "greater than 0", 4},
        BadCase{"absurd_link", "l2_mm: 130", "l2_mm: 1e300", "links.l2_mm", "must be within 0 .. 10000", 4},
        BadCase{"absurd_velocity", "velocity_mm_s: 4", "velocity_mm_s: 1e-300", "joints.d1.limits.velocity_mm_s", "must be within 0.001 .. 1e+06, got 1e-300", 0},
        BadCase{"absurd_acceleration", "acceleration_mm_s2: 20", "acceleration_mm_s2: 1e300", "joints.d1.limits.acceleration_mm_s2", "must be within", 0},
        BadCase{"absurd_range", "min_deg: -145, max_deg: 145", "min_deg: -1e300, max_deg: 145", "joints.theta4.limits.min_deg", "must be within -3600 .. 3600", 21},
        BadCase{"min_not_below_max", "min_deg: -150, max_deg: 150, velocity_deg_s: 90, acceleration_deg_s2: 360}\n    servo: {model: MX-28, id: 3",
                "min_deg: 150, max_deg: 150, velocity_deg_s: 90, acceleration_deg_s2: 360}\n    servo: {model: MX-28, id: 3",
                "joints.theta3.limits.max_deg", "greater than min_deg", 17},
        BadCase{"zero_velocity", "velocity_deg_s: 120", "velocity_deg_s: 0", "joints.theta4.limits.velocity_deg_s", "greater than 0", 0},
        BadCase{"ax_range_beyond_ticks", "min_deg: -145, max_deg: 145", "min_deg: -145, max_deg: 160",
                "joints.theta4.limits.max_deg", "cannot reach", 21},
        BadCase{"d1_not_multi_turn", "mode: multi-turn, ", "", "joints.d1.limits.max_mm", "cannot reach", 9},
        BadCase{"multi_turn_on_ax", "model: AX-12A, id: 4,", "model: AX-12A, mode: multi-turn, id: 4,", "joints.theta4.servo.mode",
                "no multi-turn", 22},
        BadCase{"unknown_servo", "model: AX-12A", "model: AX-18A", "joints.theta4.servo.model", "unknown servo model", 22},
        BadCase{"duplicate_id", "model: AX-12A, id: 4", "model: AX-12A, id: 3", "joints.theta4.servo.id", "already used", 22},
        BadCase{"bad_sign", "id: 4, zero_tick: 512, sign: 1", "id: 4, zero_tick: 512, sign: 2", "joints.theta4.servo.sign", "1 or -1", 22},
        BadCase{"fractional_id", "id: 4,", "id: 4.5,", "joints.theta4.servo.id", "integer", 22},
        BadCase{"wrong_joint_type", "type: prismatic", "type: revolute", "joints.d1.type", "PRRR", 7},
        BadCase{"missing_joint", "  theta4:", "  theta5:", "joints.theta5", "unknown key", 19},
        BadCase{"too_fast_for_servo", "velocity_deg_s: 120", "velocity_deg_s: 400", "joints.theta4.limits.velocity_deg_s", "no-load", 0},
        BadCase{"name_with_tab", "name: reference-scara", "name: \"reference\\tscara\"", "name", "printable ASCII", 3},
        BadCase{"name_with_newline", "name: reference-scara", "name: \"reference\\nscara\"", "name", "printable ASCII", 3},
        BadCase{"name_with_nul", "name: reference-scara", "name: \"reference\\0scara\"", "name", "printable ASCII", 3},
        BadCase{"name_edge_space", "name: reference-scara", "name: \" reference-scara\"", "name", "leading or trailing", 3},
        BadCase{"name_invalid_utf8", "name: reference-scara", "name: reference-\xff-scara", "name", "printable ASCII", 3},
        BadCase{"lead_unresolvable", "lead_mm_per_rev: 5", "lead_mm_per_rev: 1e300", "joints.d1.limits.max_mm", "cannot resolve", 0},
        BadCase{"mixed_protocols", "model: AX-12A, id: 4, zero_tick: 512", "model: XL430-W250, id: 4, zero_tick: 2048", "joints.theta4.servo.model",
                "XL430-W250 speaks Protocol 2.0, but joints.d1.servo.model MX-28 speaks Protocol 1.0: the servos of one bus must speak one protocol", 22},
        BadCase{"links_not_map", "links: {l1_mm: 30, l2_mm: 130, l3_mm: 110, l4_mm: 30}", "links: 5", "links", "mapping", 4}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(RobotDescription, XSeriesArmSpeaksProtocol2) {
  auto r = load_robot_description(SCARA_SAMPLES_DIR "/robot/scara-x.yaml");
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->bus.protocol, Protocol::v2);
  EXPECT_EQ(r->joints[0].servo.model->name, "XL430-W250");
  EXPECT_EQ(r->joints[0].servo.mode, ServoMode::multi_turn);
  EXPECT_EQ(r->joints[2].servo.model->name, "XM430-W350");
  auto reference = parse_robot_description(sample_text(), "robot.yaml");
  ASSERT_TRUE(reference);
  EXPECT_EQ(reference->bus.protocol, Protocol::v1);
  EXPECT_NE(r->fingerprint, reference->fingerprint);
}

TEST(RobotDescription, Protocol2IdsEndAt252) {
  std::string text = sample_text();
  for (const char* joint : {"MX-28, id: 1", "MX-28, id: 2", "MX-28, id: 3"}) {
    std::string to = joint;
    to.replace(0, 5, "MX-28(2.0)");
    text = replaced(text, joint, to);
  }
  text = replaced(text, "model: AX-12A, id: 4, zero_tick: 512", "model: XL430-W250, id: 253, zero_tick: 2048");
  const DescriptionError e = error_of(text);
  EXPECT_EQ(e.key, "joints.theta4.servo.id") << e.describe();
  EXPECT_NE(e.message.find("from 0 to 252"), std::string::npos) << e.describe();
  auto ok = parse_robot_description(replaced(text, "id: 253", "id: 252"), "robot.yaml");
  ASSERT_TRUE(ok) << ok.error().describe();
  EXPECT_EQ(ok->bus.protocol, Protocol::v2);
}

TEST(RobotDescription, PenOutsideD1TravelIsRefused) {
  const DescriptionError e = error_of(sample_text() + "pen: {draw_z_mm: 2, travel_z_mm: 40}\n");
  EXPECT_EQ(e.key, "pen.travel_z_mm");
  EXPECT_NE(e.message.find("d1 limits"), std::string::npos);
}

TEST(RobotDescription, PenClearanceIsOptionalAndWithinTheTravelHeight) {
  const auto without = parse_robot_description(sample_text() + "pen: {draw_z_mm: 2, travel_z_mm: 12}\n", "x");
  ASSERT_TRUE(without) << without.error().describe();
  EXPECT_FALSE(without->pen->clearance_mm);
  const auto with = parse_robot_description(sample_text() + "pen: {draw_z_mm: 2, travel_z_mm: 12, clearance_mm: 1.5}\n", "x");
  ASSERT_TRUE(with) << with.error().describe();
  ASSERT_TRUE(with->pen->clearance_mm);
  EXPECT_DOUBLE_EQ(*with->pen->clearance_mm, 1.5);
  EXPECT_NE(with->fingerprint, without->fingerprint);
  for (const char* bad : {"0", "-1", "10.5"}) {
    const DescriptionError e = error_of(sample_text() + "pen: {draw_z_mm: 2, travel_z_mm: 12, clearance_mm: " + bad + "}\n");
    EXPECT_EQ(e.key, "pen.clearance_mm") << bad;
    EXPECT_NE(e.message.find("at most the travel height"), std::string::npos) << e.message;
  }
}

TEST(RobotDescription, PenHeightsInvertedOrOnOneTickAreRefused) {
  DescriptionError e = error_of(sample_text() + "pen: {draw_z_mm: 20, travel_z_mm: 5}\n");
  EXPECT_EQ(e.key, "pen.travel_z_mm");
  EXPECT_NE(e.message.find("above draw_z_mm"), std::string::npos) << e.describe();
  // 5 mm per 4096 ticks: 0.0005 mm apart is the same tick.
  e = error_of(sample_text() + "pen: {draw_z_mm: 7.5, travel_z_mm: 7.5005}\n");
  EXPECT_NE(e.message.find("same servo tick"), std::string::npos) << e.describe();
}

TEST(RobotDescription, ANameOverTheLimitIsRefused) {
  const DescriptionError e = error_of(replaced(sample_text(), "name: reference-scara", "name: " + std::string(5000, 'a')));
  EXPECT_EQ(e.key, "name");
}

TEST(RobotDescription, ASecondDocumentIsRefused) {
  const DescriptionError e = error_of(sample_text() + "---\nname: other\n");
  EXPECT_NE(e.message.find("second YAML document"), std::string::npos) << e.describe();
}

TEST(RobotDescription, AGiantFileIsRefusedBeforeParsing) {
  const DescriptionError e = error_of(sample_text() + "# " + std::string(2 << 20, 'x') + "\n");
  EXPECT_NE(e.message.find("larger than"), std::string::npos) << e.describe();
}

TEST(RobotDescription, NotYamlAtAll) {
  const DescriptionError e = error_of("name: [unclosed\n");
  EXPECT_NE(e.message.find("not valid YAML"), std::string::npos);
  EXPECT_GT(e.line, 0);
  EXPECT_NE(error_of("just a string").message.find("mapping"), std::string::npos);
  EXPECT_NE(error_of("").message.find("mapping"), std::string::npos);
}

TEST(RobotDescription, MissingFileIsAnError) {
  auto r = load_robot_description("/nonexistent/robot.yaml");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().describe().find("/nonexistent/robot.yaml"), std::string::npos);
}

}  // namespace
}  // namespace scara::robot
