#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>

#include "formats/atomic_file.hpp"
#include "formats/program_csv.hpp"

namespace scara::formats {
namespace {

TEST(ProgramCsv, HeaderAndOneLinePerSampleInDegrees) {
  robot::SampledProgram p;
  robot::ProgramSample s;
  s.t_s = 0.01;
  s.pen_down = true;
  s.q = {12.5, std::numbers::pi / 2, -std::numbers::pi / 4, 0};
  s.goal_tick = {1, 2, -3, 4};
  s.moving_speed = {5, 6, 7, 8};
  p.samples = {s, s};
  const auto csv = program_csv(p);
  const std::string line = "0.010000,1,12.5000000,90.0000000,-45.0000000,0.0000000,1,2,-3,4,5,6,7,8\n";
  EXPECT_EQ(csv, std::string(kProgramCsvHeader) + "\n" + line + line);
}

class AtomicFile : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("scara-atomic-" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
  }
};

TEST_F(AtomicFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const auto path = (dir / "a.jprog").string();
  ASSERT_FALSE(write_file_atomically(path, "first\n").has_value());
  ASSERT_FALSE(write_file_atomically(path, "second\n").has_value());
  EXPECT_EQ(read_file(path), "second\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFile, FailureNamesThePathAndChangesNothing) {
  const auto missing = (dir / "no-such-folder" / "a.jprog").string();
  const auto error = write_file_atomically(missing, "x");
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find(missing), std::string::npos);
  // A directory in the way of the rename: the write fails and the directory stays.
  const auto blocked = dir / "b.jprog";
  std::filesystem::create_directories(blocked / "inside");
  EXPECT_TRUE(write_file_atomically(blocked.string(), "x").has_value());
  EXPECT_TRUE(std::filesystem::is_directory(blocked));
  EXPECT_EQ(entries(), 1u);
}

}  // namespace
}  // namespace scara::formats
