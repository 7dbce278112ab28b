#include "robot/description_write.hpp"

#include <map>
#include <sstream>
#include <vector>

#include "base/number_text.hpp"

namespace scara::robot {
namespace {

// Leaves whose value is text (quoted when written); every other leaf is a number.
bool is_text_leaf(const std::string& key) {
  const auto dot = key.rfind('.');
  const std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  return last == "name" || last == "type" || last == "model" || last == "mode";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::istringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

}  // namespace

std::string description_yaml(const RobotDescription& base, const Links& links,
                             const std::array<double, kJointCount>& zero_ticks, const std::string& comment) {
  std::map<std::string, std::string> leaves;
  std::istringstream canonical(base.canonical_form);
  std::string line;
  std::getline(canonical, line);  // the version line
  while (std::getline(canonical, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) leaves[line.substr(0, eq)] = line.substr(eq + 1);
  }
  leaves["links.l1_mm"] = format_shortest(links.l1_mm);
  leaves["links.l2_mm"] = format_shortest(links.l2_mm);
  leaves["links.l3_mm"] = format_shortest(links.l3_mm);
  leaves["links.l4_mm"] = format_shortest(links.l4_mm);
  for (std::size_t j = 0; j < kJointCount; ++j)
    leaves["joints." + std::string(kJointNames[j]) + ".servo.zero_tick"] = format_shortest(zero_ticks[j]);

  std::string out;
  std::istringstream comment_lines(comment);
  while (std::getline(comment_lines, line)) out += line.empty() ? "#\n" : "# " + line + "\n";
  // Sorted dotted keys: a parent's children are consecutive, so each level opens once.
  std::vector<std::string> open;
  for (const auto& [key, value] : leaves) {
    const std::vector<std::string> parts = split(key);
    std::size_t same = 0;
    while (same < open.size() && same + 1 < parts.size() && open[same] == parts[same]) ++same;
    open.resize(same);
    for (std::size_t k = same; k + 1 < parts.size(); ++k) {
      out += std::string(2 * k, ' ') + parts[k] + ":\n";
      open.push_back(parts[k]);
    }
    out += std::string(2 * (parts.size() - 1), ' ') + parts.back() + ": " + (is_text_leaf(key) ? quoted(value) : value) + "\n";
  }
  return out;
}

}  // namespace scara::robot
