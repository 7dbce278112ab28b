#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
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

// Past `ulimit -f` (RLIMIT_FSIZE) a write fails with EFBIG instead of killing the tool with
// SIGXFSZ: a failed write like a full disk, no temporary left, the target not created.
TEST_F(AtomicFile, AWritePastTheFileSizeLimitFailsInsteadOfKillingTheTool) {
  const auto path = (dir / "big.jprog").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    guard_outputs();
    const auto error = write_file_atomically(path, std::string(100000, 'x'));
    ::_exit(error && error->find("File too large") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the failure does not say EFBIG";
  EXPECT_EQ(entries(), 0u);
}

// SIGTERM while the bytes are being written: the temporary file goes with the process, and the
// target is not created. (Tried again when the write finished before the signal arrived.)
TEST_F(AtomicFile, AStopSignalDuringAWriteLeavesNoTemporary) {
  const auto path = (dir / "big.jprog").string();
  bool interrupted = false;
  for (int attempt = 0; attempt < 20 && !interrupted; ++attempt) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      guard_outputs();
      const std::string bytes(64u << 20, 'x');
      ::_exit(write_file_atomically(path, bytes) ? 1 : 0);
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (entries() == 0 && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(std::chrono::microseconds(200));
    ::kill(child, SIGTERM);
    int status = 0;
    ::waitpid(child, &status, 0);
    interrupted = WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM && !std::filesystem::exists(path);
    if (interrupted) {
      EXPECT_EQ(entries(), 0u) << "the temporary file was left behind";
    }
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  EXPECT_TRUE(interrupted) << "the write always finished before the signal";
}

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

mode_t mode_of(const std::string& path) {
  struct stat st{};
  EXPECT_EQ(::stat(path.c_str(), &st), 0);
  return st.st_mode;
}

TEST_F(AtomicFile, WritesThroughToACharacterDeviceInsteadOfReplacingIt) {
  ASSERT_TRUE(S_ISCHR(mode_of("/dev/null")));
  EXPECT_FALSE(write_file_atomically("/dev/null", "program\n").has_value());
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
  const auto full = write_file_atomically("/dev/full", "program\n");
  ASSERT_TRUE(full.has_value());
  EXPECT_NE(full->find("/dev/full"), std::string::npos);
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/full")));
}

TEST_F(AtomicFile, WritesThroughToAFifo) {
  const auto fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    received = s.str();
  });
  EXPECT_FALSE(write_file_atomically(fifo, "through the pipe\n").has_value());
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(S_ISFIFO(mode_of(fifo)));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFile, KeepsTheReplacedFilesMode) {
  const auto path = (dir / "secret.jprog").string();
  ASSERT_FALSE(write_file_atomically(path, "old\n").has_value());
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  ASSERT_FALSE(write_file_atomically(path, "new\n").has_value());
  EXPECT_EQ(mode_of(path) & 07777, 0600u);
  ASSERT_EQ(::chmod(path.c_str(), 0751), 0);
  ASSERT_FALSE(write_file_atomically(path, "newer\n").has_value());
  EXPECT_EQ(mode_of(path) & 07777, 0751u);
  EXPECT_EQ(read_file(path), "newer\n");
}

TEST_F(AtomicFile, KeepsTheReplacedFilesOwnerWhereAllowed) {
  if (::geteuid() != 0) GTEST_SKIP() << "only root may give a file to another user";
  const auto path = (dir / "theirs.jprog").string();
  ASSERT_FALSE(write_file_atomically(path, "old\n").has_value());
  ASSERT_EQ(::chown(path.c_str(), 1234, 1234), 0);
  ASSERT_FALSE(write_file_atomically(path, "new\n").has_value());
  struct stat st{};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 1234u);
  EXPECT_EQ(st.st_gid, 1234u);
}

TEST_F(AtomicFile, FollowsASymbolicLinkAndKeepsIt) {
  const auto target = dir / "real.jprog";
  const auto link = dir / "link.jprog";
  ASSERT_FALSE(write_file_atomically(target.string(), "old\n").has_value());
  std::filesystem::create_symlink("real.jprog", link);
  ASSERT_FALSE(write_file_atomically(link.string(), "new\n").has_value());
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(read_file(target.string()), "new\n");
  std::filesystem::create_symlink("nowhere.jprog", dir / "dangling.jprog");
  EXPECT_TRUE(write_file_atomically((dir / "dangling.jprog").string(), "x").has_value());
  EXPECT_FALSE(std::filesystem::exists(dir / "nowhere.jprog"));
}

TEST_F(AtomicFile, RefusesAReadOnlyFile) {
  const auto path = (dir / "locked.jprog").string();
  ASSERT_FALSE(write_file_atomically(path, "old\n").has_value());
  ASSERT_EQ(::chmod(path.c_str(), 0444), 0);
  const auto refusal = write_file_atomically(path, "new\n");
  ASSERT_TRUE(refusal.has_value());
  EXPECT_NE(refusal->find("read-only"), std::string::npos) << *refusal;
  EXPECT_EQ(read_file(path), "old\n");
}

TEST_F(AtomicFile, AnOutputEqualToAnInputIsFoundHoweverItIsSpelled) {
  const auto photo = (dir / "photo.jpg").string();
  ASSERT_FALSE(write_file_atomically(photo, "jpeg").has_value());
  std::filesystem::create_hard_link(photo, dir / "hard.jpg");
  std::filesystem::create_symlink("photo.jpg", dir / "soft.jpg");
  for (const auto& spelling : {photo, (dir / "." / "photo.jpg").string(), (dir / "hard.jpg").string(),
                               (dir / "soft.jpg").string()})
    EXPECT_TRUE(output_collision({photo}, {spelling}).has_value()) << spelling;
  const auto fresh = (dir / "new.svg").string();
  EXPECT_TRUE(output_collision({photo}, {fresh, (dir / "." / "new.svg").string()}).has_value());
  EXPECT_FALSE(output_collision({photo}, {fresh, (dir / "new.jprog").string()}).has_value());
  EXPECT_FALSE(output_collision({photo}, {"-", "/dev/null", "/dev/null"}).has_value());
}

TEST_F(AtomicFile, AFolderIsNotReadableAsAFile) {
  EXPECT_FALSE(read_file(dir.string()).has_value());
  ASSERT_TRUE(unreadable_reason(dir.string()).has_value());
  EXPECT_NE(unreadable_reason(dir.string())->find("folder"), std::string::npos);
  EXPECT_TRUE(unreadable_reason((dir / "missing").string()).has_value());
}

TEST(FlushOutput, AFailedWriteIsReported) {
  std::ostringstream good;
  good << "ok";
  EXPECT_FALSE(flush_output(good).has_value());
  std::ofstream full("/dev/full");
  full << std::string(1 << 16, 'x');
  EXPECT_TRUE(flush_output(full).has_value());
}

}  // namespace
}  // namespace scara::formats
