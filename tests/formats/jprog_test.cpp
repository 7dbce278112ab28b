#include "formats/jprog.hpp"

#include <gtest/gtest.h>

#include <clocale>
#include <locale>
#include <cmath>
#include <random>

#include "robot/program_check.hpp"
#include "base/sha256.hpp"
#include "test_programs.hpp"
#include "robot/units.hpp"

namespace scara::formats {
namespace {

constexpr double kDeg = robot::kRadPerDeg;

class JprogTest : public ::testing::Test {
 protected:
  robot::RobotDescription robot = test::reference_robot();
  Program program = test::smooth_program(robot, {5, 10 * kDeg, 40 * kDeg, -20 * kDeg},
                                         {12, -25 * kDeg, 70 * kDeg, 15 * kDeg}, 3.0);
  std::string text() const {
    auto t = write_jprog(program);
    EXPECT_TRUE(t.has_value()) << t.error().describe();
    return *t;
  }
};

//! `text` with its 'end' line recomputed, so a structural edit is seen by the structure checks.
std::string reseal(std::string text, long sample_delta = 0) {
  const auto end = text.rfind("end ");
  const auto count_end = text.find(' ', end + 4);
  const long count = std::stol(text.substr(end + 4, count_end - end - 4)) + sample_delta;
  text.erase(end);
  return text + "end " + std::to_string(count) + " " + sha256_hex(text) + "\n";
}

int line_of(const std::string& text, std::string_view needle) {
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

TEST_F(JprogTest, WriteReadWriteGivesTheSameBytes) {
  const std::string first = text();
  const auto read = read_jprog(first);
  ASSERT_TRUE(read.has_value()) << read.error().describe();
  const auto second = write_jprog(*read);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(first, *second);
}

TEST_F(JprogTest, ReadBackKeepsEveryValue) {
  const auto read = read_jprog(text());
  ASSERT_TRUE(read.has_value()) << read.error().describe();
  const auto& h = read->header;
  EXPECT_EQ(h.generator, program.header.generator);
  EXPECT_EQ(h.photo_sha256, program.header.photo_sha256);
  EXPECT_EQ(h.robot_fingerprint, robot.fingerprint);
  EXPECT_EQ(h.options, program.header.options);
  EXPECT_EQ(h.notes, program.header.notes);
  EXPECT_EQ(h.summary.lifts, 1);
  ASSERT_EQ(read->body.samples.size(), program.body.samples.size());
  ASSERT_EQ(read->body.segments.size(), 2u);
  EXPECT_EQ(read->body.segments[1].kind, robot::SegmentKind::draw);
  EXPECT_EQ(read->body.segments[1].ring, 0);
  EXPECT_EQ(read->body.segments[1].first_sample, program.body.segments[1].first_sample);
  for (std::size_t i = 0; i < program.body.samples.size(); ++i) {
    const auto& a = program.body.samples[i];
    const auto& b = read->body.samples[i];
    EXPECT_NEAR(a.t_s, b.t_s, 5e-7);
    EXPECT_EQ(a.pen_down, b.pen_down);
    EXPECT_NEAR(a.q.d1_mm, b.q.d1_mm, 6e-8);
    EXPECT_NEAR(a.q.theta3_rad, b.q.theta3_rad, 6e-8 * kDeg);
    EXPECT_EQ(a.goal_tick, b.goal_tick);
    EXPECT_EQ(a.moving_speed, b.moving_speed);
  }
}

TEST_F(JprogTest, ReadBackProgramStillPassesTheRobotCheck) {
  const auto original = robot::check_program(robot, program.body);
  ASSERT_FALSE(original.has_value()) << original->describe();
  const auto read = read_jprog(text());
  ASSERT_TRUE(read.has_value());
  const auto violation = robot::check_program(robot, read->body);
  EXPECT_FALSE(violation.has_value()) << violation->describe();
}

struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  std::string do_grouping() const override { return "\3"; }
  char do_thousands_sep() const override { return '.'; }
};

TEST_F(JprogTest, OutputDoesNotDependOnTheGlobalLocale) {
  const std::string c_locale = text();
  // A global C++ locale with a decimal comma and digit grouping, and a C locale with one if installed.
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"})
    if (std::setlocale(LC_ALL, name)) break;
  const std::string other = text();
  std::setlocale(LC_ALL, "C");
  std::locale::global(previous);
  EXPECT_EQ(c_locale, other);
}

TEST_F(JprogTest, LastLineCarriesCountAndChecksumOfEverythingBefore) {
  const std::string t = text();
  const auto end = t.rfind("end ");
  EXPECT_EQ(t.substr(end), "end " + std::to_string(program.body.samples.size()) + " " +
                               sha256_hex(t.substr(0, end)) + "\n");
}

TEST_F(JprogTest, EditedDigitIsCaughtByTheChecksum) {
  std::string t = text();
  const auto pos = t.find("\n0.500000 ");
  ASSERT_NE(pos, std::string::npos);
  t[pos + 3] = '6';  // 0.500000 -> 0.600000: still well-formed
  const auto read = read_jprog(t, "p.jprog");
  ASSERT_FALSE(read.has_value());
  EXPECT_NE(read.error().message.find("SHA-256"), std::string::npos) << read.error().describe();
  EXPECT_EQ(read.error().line, line_of(t, "\nend ") + 1);
  EXPECT_EQ(read.error().kind, JprogError::Kind::integrity);
}

TEST_F(JprogTest, TruncationIsDetected) {
  const std::string t = text();
  const auto mid = t.size() / 2;
  const auto cut_mid_line = read_jprog(t.substr(0, mid));
  ASSERT_FALSE(cut_mid_line.has_value());
  EXPECT_NE(cut_mid_line.error().message.find("truncated"), std::string::npos);
  const auto cut_at_line = read_jprog(t.substr(0, t.rfind('\n', mid) + 1));
  ASSERT_FALSE(cut_at_line.has_value());
  EXPECT_NE(cut_at_line.error().message.find("truncated"), std::string::npos);
  EXPECT_EQ(cut_mid_line.error().kind, JprogError::Kind::integrity);
  EXPECT_EQ(cut_at_line.error().kind, JprogError::Kind::integrity);
}

TEST_F(JprogTest, LostSampleLineIsDetectedByTheCount) {
  std::string t = text();
  const auto pos = t.find("\n0.500000 ");
  t.erase(pos + 1, t.find('\n', pos + 1) - pos);
  const auto end = t.rfind("end ");
  const auto sealed = t.substr(0, t.find(' ', end + 4)) + " " + sha256_hex(t.substr(0, end)) + "\n";
  const auto read = read_jprog(sealed);
  ASSERT_FALSE(read.has_value());
  EXPECT_NE(read.error().message.find("lines lost or added"), std::string::npos) << read.error().describe();
  EXPECT_EQ(read.error().kind, JprogError::Kind::integrity);
}

struct Malformed {
  std::string name;
  std::string from;
  std::string to;
  std::string expect_in_message;
};

TEST_F(JprogTest, MalformedLinesAreNamedWithTheirLineNumber) {
  const std::string good = text();
  const std::vector<Malformed> cases = {
      {"magic", "JPROG 1\n", "JPRG 1\n", "not a JPROG file"},
      {"version", "JPROG 1\n", "JPROG 2\n", "unsupported JPROG version"},
      {"bad hex", "photo_sha256 " + program.header.photo_sha256, "photo_sha256 ABC", "photo_sha256"},
      {"missing key", "robot_name " + robot.name + "\n", "", "robot_name"},
      {"duplicate option", "option phi_deg 0\n", "option phi_deg 0\noption phi_deg 1\n", "given twice"},
      {"period", "period_s 0.010000", "period_s 0.01", "period_s"},
      {"columns", "columns t_s pen", "columns t pen", "columns"},
      {"summary key", "summary lifts 1", "summary lifts -1", "lifts"},
      {"field count", "\n2.500000 1 ", "\n2.500000 1 1 ", "expected 14 fields"},
      {"decimals", "\n2.500000 ", "\n2.5 ", "t_s"},
      {"pen", "\n2.500000 1 ", "\n2.500000 2 ", "pen"},
      {"double space", "\n2.500000 1 ", "\n2.500000  1 ", "single spaces"},
      {"segment kind", "segment draw 0", "segment paint 0", "segment"},
      {"segment ring", "segment draw 0", "segment draw", "ring"},
      {"ring on travel", "segment approach", "segment approach 3", "no ring"},
      {"speed range", " 1 1 1 1\n", " 1 1 1 70000\n", "speed4"},
      {"negative zero", "\n2.500000 1 ", "\n-0.000000 1 ", "t_s"},
      {"carriage return", "JPROG 1\n", "JPROG 1\r\n", "carriage return"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    std::string t = good;
    const auto pos = t.find(c.from);
    ASSERT_NE(pos, std::string::npos);
    t.replace(pos, c.from.size(), c.to);
    const int expected_line = line_of(good, c.from.front() == '\n' ? c.from.substr(1) : c.from);
    const auto read = read_jprog(reseal(t), "bad.jprog");
    ASSERT_FALSE(read.has_value());
    EXPECT_NE(read.error().message.find(c.expect_in_message), std::string::npos) << read.error().describe();
    if (c.name != "duplicate option") {
      EXPECT_EQ(read.error().line, expected_line) << read.error().describe();
    }
    EXPECT_EQ(read.error().describe().substr(0, 10), "bad.jprog:");
    EXPECT_EQ(read.error().kind, JprogError::Kind::malformed) << c.name;
  }
}

TEST_F(JprogTest, PenClearanceRoundTripsAndIsOptional) {
  EXPECT_EQ(text().find("pen_clearance"), std::string::npos);
  program.body.clearance = robot::PenClearance{.d1_mm = 8.5, .stretch_mm = 0.21};
  const std::string with = text();
  EXPECT_NE(with.find("period_s 0.010000\npen_clearance d1_mm 8.500000 stretch_mm 0.210000\ncolumns "), std::string::npos);
  const auto read = read_jprog(with);
  ASSERT_TRUE(read.has_value()) << read.error().describe();
  ASSERT_TRUE(read->body.clearance.has_value());
  EXPECT_EQ(read->body.clearance->d1_mm, 8.5);
  EXPECT_EQ(read->body.clearance->stretch_mm, 0.21);
  const auto again = write_jprog(*read);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, with);
  for (const std::string bad : {"pen_clearance d1_mm 8.5 stretch_mm 0.210000", "pen_clearance d1_mm 8.500000 stretch_mm -0.210000",
                                "pen_clearance stretch_mm 0.210000 d1_mm 8.500000", "pen_clearance d1_mm 8.500000"}) {
    SCOPED_TRACE(bad);
    std::string t = with;
    const std::string good_line = "pen_clearance d1_mm 8.500000 stretch_mm 0.210000";
    t.replace(t.find(good_line), good_line.size(), bad);
    const auto r = read_jprog(reseal(t), "bad.jprog");
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().line, line_of(with, good_line)) << r.error().describe();
    EXPECT_NE(r.error().message.find("pen_clearance"), std::string::npos) << r.error().describe();
  }
}

TEST_F(JprogTest, TextAfterTheEndLineIsRefused) {
  const auto read = read_jprog(text() + "extra\n");
  ASSERT_FALSE(read.has_value());
  EXPECT_NE(read.error().message.find("after the 'end' line"), std::string::npos);
}

TEST_F(JprogTest, InvalidUtf8IsRefusedOnItsLine) {
  std::string t = text();
  const auto pos = t.find("note made");
  t.insert(pos + 5, "\xc3\x28");
  const auto read = read_jprog(reseal(t));
  ASSERT_FALSE(read.has_value());
  EXPECT_EQ(read.error().line, 2);
  EXPECT_NE(read.error().message.find("UTF-8"), std::string::npos);
}

TEST_F(JprogTest, Utf8NotesRoundTrip) {
  program.header.notes.push_back("Werkstück ø 70 mm");
  const auto read = read_jprog(text());
  ASSERT_TRUE(read.has_value()) << read.error().describe();
  EXPECT_EQ(read->header.notes.back(), "Werkstück ø 70 mm");
}

TEST_F(JprogTest, WriterRefusesWhatItCannotRepresent) {
  auto gap = program;
  gap.body.segments[1].first_sample += 1;
  EXPECT_FALSE(write_jprog(gap).has_value());
  auto nan = program;
  nan.body.samples[3].q.theta2_rad = std::nan("");
  EXPECT_FALSE(write_jprog(nan).has_value());
  auto key = program;
  key.header.options.push_back({"bad key", "1"});
  EXPECT_FALSE(write_jprog(key).has_value());
  auto newline = program;
  newline.header.notes.push_back("two\nlines");
  EXPECT_FALSE(write_jprog(newline).has_value());
  auto ringless = program;
  ringless.body.segments[1].ring = -1;
  EXPECT_FALSE(write_jprog(ringless).has_value());
}

// Random single-byte edits (fixed seed): every edit is refused, none is accepted or crashes.
TEST_F(JprogTest, RandomByteEditsAreAllRefused) {
  const std::string good = text();
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<std::size_t> where(0, good.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  int refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string t = good;
    const auto i = where(rng);
    const auto b = static_cast<char>(byte(rng));
    if (t[i] == b) continue;
    t[i] = b;
    const auto read = read_jprog(t);
    EXPECT_FALSE(read.has_value()) << "edit at byte " << i << " accepted";
    ++refused;
  }
  EXPECT_GT(refused, 250);
}

}  // namespace
}  // namespace scara::formats
