#pragma once
// The fixed vocabulary of JPROG v1 shared by its writer and reader (formats/JPROG.md).
#include <array>
#include <optional>
#include <string_view>

#include "robot/program.hpp"

namespace scara::formats::jprog {

inline constexpr std::string_view kMagic = "JPROG";
inline constexpr std::string_view kColumns =
    "t_s pen d1_mm theta2_deg theta3_deg theta4_deg goal1 goal2 goal3 goal4 speed1 speed2 speed3 speed4";
inline constexpr std::string_view kUnits = "s 0/1 mm deg deg deg tick tick tick tick speed speed speed speed";
inline constexpr std::size_t kSampleFields = 14;

inline constexpr int kTimeDecimals = 6;     //!< t_s and period_s: 1 us
inline constexpr int kJointDecimals = 7;    //!< d1 in mm, revolute joints in degrees
inline constexpr int kSummaryDecimals = 6;

//! SHA-256 hex: exactly 64 lowercase hex digits.
bool is_hex64(std::string_view s);
//! A key or a word: one or more of [a-z0-9_.-].
bool is_word(std::string_view s);
//! Free text on one line: no control characters, no leading or trailing space.
bool is_line_text(std::string_view s);
//! Whether the whole text is valid UTF-8 (no overlongs, no surrogates).
bool is_utf8(std::string_view s);

std::optional<robot::SegmentKind> parse_segment_kind(std::string_view s);

}  // namespace scara::formats::jprog
