#include "robot/shortest_text.hpp"

#include <array>
#include <charconv>

namespace scara::robot {

std::string format_shortest(double value) {
  if (value == 0) value = 0;  // no "-0"
  std::array<char, 32> buffer{};  // the longest shortest form of a double has 24 characters
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace scara::robot
