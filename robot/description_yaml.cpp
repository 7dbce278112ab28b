#include "robot/description_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "robot/servo_conversion.hpp"
#include "base/number_text.hpp"
#include "base/sha256.hpp"
#include "robot/units.hpp"
#include "base/yaml_document.hpp"

namespace scara::robot {
namespace {

constexpr std::string_view kCanonicalHeader = "scara-robot-description/1\n";
constexpr std::int64_t kMinRangeTicks = 10;      // fewer ticks over a joint's range cannot draw anything
constexpr std::size_t kMaxNameBytes = 256;
constexpr std::size_t kMaxDescriptionBytes = 1 << 20;  // a real description has a few kB

//! Printable ASCII, no edge space: a name that every output (JPROG header, terminal, SVG) carries as is.
bool is_plain_name(std::string_view name) {
  for (char c : name)
    if (c < 0x20 || c > 0x7e) return false;
  return !name.empty() && name.size() <= kMaxNameBytes && name.front() != ' ' && name.back() != ' ';
}

struct ParseFailure {
  std::string key;
  int line;
  std::string message;
};

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

// Reads one description, remembering every effective leaf for the canonical form.
class Reader {
 public:
  std::map<std::string, std::string> canonical;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, std::string message) const {
    throw ParseFailure{key, line_of(at), std::move(message)};
  }

  void require_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(node, path, "must be a mapping of keys");
  }

  // Every required key present, nothing unknown, no key twice.
  void check_keys(const YAML::Node& node, const std::string& path,
                  std::initializer_list<std::string_view> required,
                  std::initializer_list<std::string_view> optional = {}) const {
    require_map(node, path);
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const YAML::Node& key_node = entry.first;
      if (!key_node.IsScalar()) fail(key_node, path, "keys must be plain names");
      const std::string key = key_node.Scalar();
      bool known = false;
      for (std::string_view k : required) known = known || k == key;
      for (std::string_view k : optional) known = known || k == key;
      if (!known) fail(key_node, join(path, key), "unknown key");
      if (!seen.insert(key).second) fail(key_node, join(path, key), "key given twice");
    }
    for (std::string_view k : required)
      if (!seen.count(std::string(k))) fail(node, join(path, k), "missing key");
  }

  std::string plain_scalar(const YAML::Node& node, const std::string& path,
                           std::string_view what) const {
    if (!node.IsScalar()) fail(node, path, "must be " + std::string(what));
    if (node.Tag() != "?") fail(node, path, "must be " + std::string(what) + ", not a quoted string");
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& path) {
    const std::string text = plain_scalar(node, path, "a number");
    double value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
      fail(node, path, "must be a number, got '" + text + "'");
    if (!std::isfinite(value)) fail(node, path, "must be finite, got '" + text + "'");
    canonical[path] = format_shortest(value);
    return value;
  }

  long long integer(const YAML::Node& node, const std::string& path) {
    const std::string text = plain_scalar(node, path, "an integer");
    long long value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
      fail(node, path, "must be an integer, got '" + text + "'");
    canonical[path] = std::to_string(value);
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar()) fail(node, path, "must be a text value");
    canonical[path] = node.Scalar();
    return node.Scalar();
  }

  void record_default(const std::string& path, std::string value) { canonical[path] = std::move(value); }
};

// Physically sensible ranges, in the file's units: a value outside is a typo or an attack (1e300
// overflows the kinematics, 1e-300 a motion's duration), never an arm.
constexpr double kMaxLengthMm = 10000;       // a link or a joint range of 10 m
constexpr double kMaxAngleDeg = 3600;        // ten turns: past any multi-turn servo's range
constexpr double kMinRate = 1e-3;            // velocity or acceleration, mm or deg per s (s²)
constexpr double kMaxRate = 1e6;

// Refuses a value outside [lo, hi], naming the field and the range.
void check_range(Reader& r, const YAML::Node& node, const std::string& path, double value, double lo, double hi) {
  if (value >= lo && value <= hi) return;
  if (lo > 0 && !(value > 0)) r.fail(node, path, "must be greater than 0");
  r.fail(node, path, "must be within " + format_shortest(lo) + " .. " + format_shortest(hi) + ", got " + format_shortest(value));
}

Links read_links(Reader& r, const YAML::Node& node) {
  r.check_keys(node, "links", {"l1_mm", "l2_mm", "l3_mm", "l4_mm"});
  Links links;
  const std::pair<const char*, double*> fields[] = {
      {"l1_mm", &links.l1_mm}, {"l2_mm", &links.l2_mm}, {"l3_mm", &links.l3_mm}, {"l4_mm", &links.l4_mm}};
  for (auto [key, out] : fields) {
    const std::string path = join("links", key);
    *out = r.number(node[key], path);
    if (*out < 0) r.fail(node[key], path, "a length cannot be negative");
    check_range(r, node[key], path, *out, 0, kMaxLengthMm);
  }
  if (links.l2_mm == 0) r.fail(node["l2_mm"], "links.l2_mm", "must be greater than 0");
  if (links.l3_mm == 0) r.fail(node["l3_mm"], "links.l3_mm", "must be greater than 0");
  return links;
}

void read_limits(Reader& r, const YAML::Node& node, const std::string& path, JointType type,
                 JointLimits& limits) {
  const bool prismatic = type == JointType::prismatic;
  const char* min_key = prismatic ? "min_mm" : "min_deg";
  const char* max_key = prismatic ? "max_mm" : "max_deg";
  const char* vel_key = prismatic ? "velocity_mm_s" : "velocity_deg_s";
  const char* acc_key = prismatic ? "acceleration_mm_s2" : "acceleration_deg_s2";
  const char* fol_key = prismatic ? "following_error_mm" : "following_error_deg";
  r.check_keys(node, path, {min_key, max_key, vel_key, acc_key}, {fol_key});
  const double scale = prismatic ? 1.0 : kRadPerDeg;
  const double most = prismatic ? kMaxLengthMm : kMaxAngleDeg;
  const auto read = [&](const char* key, double lo, double hi) {
    const double value = r.number(node[key], join(path, key));
    check_range(r, node[key], join(path, key), value, lo, hi);
    return scale * value;
  };
  limits.min = read(min_key, -most, most);
  limits.max = read(max_key, -most, most);
  if (!(limits.min < limits.max))
    r.fail(node[max_key], join(path, max_key), std::string("must be greater than ") + min_key);
  limits.velocity = read(vel_key, kMinRate, kMaxRate);
  limits.acceleration = read(acc_key, kMinRate, kMaxRate);
  const double default_following = prismatic ? 1.0 : 5.0;  // mm or deg
  if (node[fol_key]) {
    limits.following_error = read(fol_key, 0, most);
    if (!(limits.following_error > 0))
      r.fail(node[fol_key], join(path, fol_key), "must be greater than 0");
  } else {
    limits.following_error = scale * default_following;
    r.record_default(join(path, fol_key), format_shortest(default_following));
  }
}

void read_servo(Reader& r, const YAML::Node& node, const std::string& path, ServoConfig& servo) {
  r.check_keys(node, path, {"model", "id", "zero_tick", "sign"}, {"mode"});
  const std::string model = r.text(node["model"], join(path, "model"));
  servo.model = find_servo_model(model);
  if (!servo.model) {
    std::string known;
    for (const ServoModel& m : servo_models()) known += (known.empty() ? "" : ", ") + std::string(m.name);
    r.fail(node["model"], join(path, "model"), "unknown servo model '" + model + "' (known: " + known + ")");
  }
  const long long id = r.integer(node["id"], join(path, "id"));
  const int max_id = servo.model->protocol == Protocol::v2 ? 252 : 253;  // 2.0: 253 is a header byte
  if (id < 0 || id > max_id) r.fail(node["id"], join(path, "id"), "must be a bus ID from 0 to " + std::to_string(max_id));
  servo.id = static_cast<int>(id);
  // A number, not only an integer: a fitted zero lies between two ticks.
  const double zero = r.number(node["zero_tick"], join(path, "zero_tick"));
  if (zero < -1000000 || zero > 1000000) r.fail(node["zero_tick"], join(path, "zero_tick"), "is out of any servo's range");
  servo.zero_tick = zero;
  const long long sign = r.integer(node["sign"], join(path, "sign"));
  if (sign != 1 && sign != -1) r.fail(node["sign"], join(path, "sign"), "must be 1 or -1");
  servo.sign = static_cast<int>(sign);
  servo.mode = ServoMode::joint;
  if (node["mode"]) {
    const std::string mode = r.text(node["mode"], join(path, "mode"));
    if (mode == "multi-turn") servo.mode = ServoMode::multi_turn;
    else if (mode != "joint") r.fail(node["mode"], join(path, "mode"), "must be 'joint' or 'multi-turn', got '" + mode + "'");
    if (servo.mode == ServoMode::multi_turn && !servo.model->has_multi_turn)
      r.fail(node["mode"], join(path, "mode"), model + " has no multi-turn mode");
  } else {
    r.record_default(join(path, "mode"), "joint");
  }
}

// The servo must reach the whole joint range in ticks, and move as fast as the velocity limit.
void check_joint_against_servo(Reader& r, const YAML::Node& node, const std::string& path,
                               const JointDescription& joint) {
  const TickRange range = servo_tick_range(joint.servo);
  const bool prismatic = joint.type == JointType::prismatic;
  const char* ends[] = {prismatic ? "min_mm" : "min_deg", prismatic ? "max_mm" : "max_deg"};
  const double values[] = {joint.limits.min, joint.limits.max};
  for (int i = 0; i < 2; ++i) {
    const TickConversion c = joint_to_tick(joint, values[i]);
    if (!range.contains(c.tick)) {
      std::ostringstream msg;
      msg << "the servo cannot reach this end of the range: it needs tick " << c.tick << ", but "
          << joint.servo.model->name << (joint.servo.mode == ServoMode::multi_turn ? " (multi-turn)" : " (joint mode)")
          << " accepts " << range.min_tick << ".." << range.max_tick;
      r.fail(node["limits"][ends[i]], join(path, std::string("limits.") + ends[i]), msg.str());
    }
  }
  const auto span = std::abs(joint_to_tick(joint, joint.limits.max).tick - joint_to_tick(joint, joint.limits.min).tick);
  if (span < kMinRangeTicks)
    r.fail(node["limits"][ends[1]], join(path, std::string("limits.") + ends[1]),
           "the servo cannot resolve this range: it spans " + std::to_string(span) + " ticks, at least " +
               std::to_string(kMinRangeTicks) + " are needed");
  const double needed = joint_speed_to_moving_speed(joint, joint.limits.velocity);
  const double no_load = joint.servo.model->no_load_speed_rad_s() * joint.servo.model->speed_units_per_rad_s();
  if (needed > no_load) {
    const char* key = prismatic ? "velocity_mm_s" : "velocity_deg_s";
    r.fail(node["limits"][key], join(path, std::string("limits.") + key),
           "is faster than the servo's no-load speed (" + format_shortest(joint.servo.model->no_load_speed_rpm) + " rpm)");
  }
}

JointDescription read_joint(Reader& r, const YAML::Node& node, const std::string& path, JointType expected) {
  const bool prismatic = expected == JointType::prismatic;
  if (prismatic) r.check_keys(node, path, {"type", "lead_mm_per_rev", "limits", "servo"});
  else r.check_keys(node, path, {"type", "limits", "servo"});
  JointDescription joint;
  const std::string type = r.text(node["type"], join(path, "type"));
  const char* expected_name = prismatic ? "prismatic" : "revolute";
  if (type != expected_name)
    r.fail(node["type"], join(path, "type"), std::string("must be '") + expected_name + "' (the arm is PRRR), got '" + type + "'");
  joint.type = expected;
  if (prismatic) {
    joint.lead_mm_per_rev = r.number(node["lead_mm_per_rev"], join(path, "lead_mm_per_rev"));
    if (!(joint.lead_mm_per_rev > 0)) r.fail(node["lead_mm_per_rev"], join(path, "lead_mm_per_rev"), "must be greater than 0");
  }
  read_limits(r, node["limits"], join(path, "limits"), expected, joint.limits);
  read_servo(r, node["servo"], join(path, "servo"), joint.servo);
  check_joint_against_servo(r, node, path, joint);
  return joint;
}

RobotDescription read_description(Reader& r, const YAML::Node& root) {
  if (!root.IsMap()) r.fail(root, "", "the description must be a YAML mapping");
  r.check_keys(root, "", {"name", "links", "joints"}, {"bus", "pen"});
  RobotDescription robot;
  robot.name = r.text(root["name"], "name");
  if (!is_plain_name(robot.name))
    r.fail(root["name"], "name", "must be 1 to " + std::to_string(kMaxNameBytes) +
                                     " printable ASCII characters without a leading or trailing space");
  robot.links = read_links(r, root["links"]);

  const YAML::Node joints = root["joints"];
  r.check_keys(joints, "joints", {"d1", "theta2", "theta3", "theta4"});
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const std::string name(kJointNames[i]);
    robot.joints[i] = read_joint(r, joints[name], join("joints", name),
                                 i == 0 ? JointType::prismatic : JointType::revolute);
  }
  // One bus, one protocol: a Protocol 1.0 servo ignores 2.0 packets and the other way round.
  robot.bus.protocol = robot.joints[0].servo.model->protocol;
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const ServoModel& m = *robot.joints[i].servo.model;
    if (m.protocol == robot.bus.protocol) continue;
    const std::string key = "joints." + std::string(kJointNames[i]) + ".servo.model";
    r.fail(joints[std::string(kJointNames[i])]["servo"]["model"], key,
           std::string(m.name) + " speaks Protocol " + protocol_name(m.protocol) + ", but joints.d1.servo.model " +
               std::string(robot.joints[0].servo.model->name) + " speaks Protocol " + protocol_name(robot.bus.protocol) +
               ": the servos of one bus must speak one protocol (an MX-28 can be flashed to 2.0 as MX-28(2.0))");
  }
  for (std::size_t i = 0; i < kJointCount; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (robot.joints[i].servo.id == robot.joints[j].servo.id)
        r.fail(joints[std::string(kJointNames[i])]["servo"]["id"], "joints." + std::string(kJointNames[i]) + ".servo.id",
               "is already used by joints." + std::string(kJointNames[j]));

  if (root["bus"]) {
    r.check_keys(root["bus"], "bus", {}, {"baud_rate"});
    if (root["bus"]["baud_rate"]) {
      const long long baud = r.integer(root["bus"]["baud_rate"], "bus.baud_rate");
      if (baud < 1200 || baud > 4500000) r.fail(root["bus"]["baud_rate"], "bus.baud_rate", "must be between 1200 and 4500000 bps");
      robot.bus.baud_rate = static_cast<int>(baud);
    }
  }
  if (!r.canonical.count("bus.baud_rate")) r.record_default("bus.baud_rate", std::to_string(robot.bus.baud_rate));

  if (root["pen"]) {
    const YAML::Node pen = root["pen"];
    r.check_keys(pen, "pen", {"draw_z_mm", "travel_z_mm"}, {"clearance_mm"});
    PenHeights heights;
    heights.draw_z_mm = r.number(pen["draw_z_mm"], "pen.draw_z_mm");
    heights.travel_z_mm = r.number(pen["travel_z_mm"], "pen.travel_z_mm");
    const JointLimits& z = robot.joints[0].limits;
    const std::pair<const char*, double> heights_by_key[] = {{"draw_z_mm", heights.draw_z_mm},
                                                             {"travel_z_mm", heights.travel_z_mm}};
    for (auto [key, v] : heights_by_key)
      if (v < z.min || v > z.max) r.fail(pen[key], join("pen", key), "must lie within the d1 limits");
    if (!(heights.travel_z_mm > heights.draw_z_mm)) r.fail(pen["travel_z_mm"], "pen.travel_z_mm", "must be above draw_z_mm");
    const JointDescription& d1 = robot.joints[0];
    if (joint_to_tick(d1, heights.draw_z_mm).tick == joint_to_tick(d1, heights.travel_z_mm).tick)
      r.fail(pen["travel_z_mm"], "pen.travel_z_mm", "is the same servo tick as draw_z_mm: the pen would not move");
    if (pen["clearance_mm"]) {
      const double c = r.number(pen["clearance_mm"], "pen.clearance_mm");
      if (!(c > 0) || c > std::abs(heights.travel_z_mm - heights.draw_z_mm))
        r.fail(pen["clearance_mm"], "pen.clearance_mm", "must be greater than 0 and at most the travel height above draw_z_mm");
      heights.clearance_mm = c;
    }
    robot.pen = heights;
  }
  return robot;
}

}  // namespace

std::string DescriptionError::describe() const {
  std::ostringstream out;
  out << source;
  if (line > 0) out << ':' << line;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

Expected<RobotDescription, DescriptionError> parse_robot_description(const std::string& yaml_text,
                                                                     const std::string& source) {
  Reader reader;
  try {
    if (yaml_text.size() > kMaxDescriptionBytes)
      return Unexpected(DescriptionError{source, "", 0, "larger than " + std::to_string(kMaxDescriptionBytes) +
                                                            " bytes, not a robot description"});
    const YamlDocument document = load_yaml_document(yaml_text);
    if (document.second_line > 0)
      return Unexpected(DescriptionError{source, "", document.second_line, "a second YAML document: one description per file"});
    const YAML::Node& root = document.root;
    RobotDescription robot = read_description(reader, root);
    std::string canonical(kCanonicalHeader);
    for (const auto& [key, value] : reader.canonical) canonical += key + "=" + value + "\n";
    robot.canonical_form = std::move(canonical);
    robot.fingerprint = sha256_hex(robot.canonical_form);
    return robot;
  } catch (const ParseFailure& f) {
    return Unexpected(DescriptionError{source, f.key, f.line, f.message});
  } catch (const YAML::Exception& e) {
    return Unexpected(DescriptionError{source, "", e.mark.line >= 0 ? e.mark.line + 1 : 0, "not valid YAML: " + e.msg});
  }
}

Expected<RobotDescription, DescriptionError> load_robot_description(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Unexpected(DescriptionError{path, "", 0, "is a folder, not a robot description"});
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) > kMaxDescriptionBytes)
    return Unexpected(DescriptionError{path, "", 0, "larger than " + std::to_string(kMaxDescriptionBytes) + " bytes, not a robot description"});
  std::ifstream in(path, std::ios::binary);
  if (!in) return Unexpected(DescriptionError{path, "", 0, "cannot open the robot description"});
  // At most one byte over the limit, so that /dev/zero or a growing file is refused, not read forever.
  std::string text(kMaxDescriptionBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) return Unexpected(DescriptionError{path, "", 0, "cannot read the robot description"});
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_robot_description(text, path);
}

}  // namespace scara::robot
