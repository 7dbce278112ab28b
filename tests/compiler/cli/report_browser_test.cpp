// scara-prog report rendered in a real browser: headless Chromium (installed by setup.sh) loads
// each page from file://, runs its script, and the rendered DOM is checked for every section, the
// number of series and limit lines per chart, the script's completion marker and no script error.
// Screenshots (and the page with every section) are kept in SCARA_REPORT_ARTEFACTS.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "compiler/cli/scara_prog.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler::cli {
namespace {

namespace fs = std::filesystem;

const std::string kSamples = SCARA_SAMPLES_DIR;
const std::string kRobot = kSamples + "/robot/scara.yaml";
const fs::path kArtefacts = SCARA_REPORT_ARTEFACTS;

//! stdout of a shell command (stderr dropped), and its exit status.
std::pair<std::string, int> shell(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (!pipe) return {"", -1};
  std::array<char, 65536> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) out.append(buffer.data(), n);
  return {out, ::pclose(pipe)};
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

class Browser : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("scara-report-browser-" + std::to_string(::getpid()));

  void SetUp() override {
    fs::create_directories(dir);
    fs::create_directories(kArtefacts);
    ASSERT_EQ(shell("command -v chromium").second, 0) << "chromium is not installed (setup.sh installs it)";
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  void report(std::vector<std::string> args) {
    args.insert(args.begin(), {"scara-prog", "report"});
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    ASSERT_EQ(run_scara_prog(static_cast<int>(argv.size()), argv.data(), out, err), kExitOk) << err.str();
  }

  //! Chromium with a fresh profile and nothing that reaches the network.
  std::pair<std::string, int> chromium(const std::string& mode, const std::string& html) {
    char profile[] = "/tmp/scara-chromium-XXXXXX";
    if (!::mkdtemp(profile)) return {"", -1};
    auto result = shell(
        "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
        std::string(profile) + " " + mode + " " + quoted("file://" + html));
    fs::remove_all(profile);
    return result;
  }
  std::string dom(const std::string& html) {
    auto [text, status] = chromium("--dump-dom", html);
    EXPECT_EQ(status, 0);
    return text;
  }
  void screenshot(const std::string& html, const std::string& name, int height) {
    const auto png = kArtefacts / name;
    fs::remove(png);
    chromium("--window-size=1100," + std::to_string(height) + " --screenshot=" + quoted(png.string()), html);
    const auto bytes = formats::read_file(png.string());
    ASSERT_TRUE(bytes) << "no screenshot " << png;
    EXPECT_EQ(bytes->substr(0, 8), "\x89PNG\r\n\x1a\n");
  }
};

struct Counts {
  std::size_t series = 0, limits = 0, peaks = 0;
  std::string declared_series, declared_limits;
};

std::size_t count(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string_view::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::string attribute(std::string_view tag, const std::string& name) {
  const auto at = tag.find(" " + name + "=\"");
  if (at == std::string_view::npos) return "";
  const auto start = at + name.size() + 3;
  return std::string(tag.substr(start, tag.find('"', start) - start));
}

//! Every chart of the rendered page by its data-chart id.
std::map<std::string, Counts> charts(const std::string& dom) {
  std::map<std::string, Counts> out;
  for (auto at = dom.find("<svg "); at != std::string::npos; at = dom.find("<svg ", at + 1)) {
    const std::string_view tag(dom.data() + at, dom.find('>', at) - at);
    const std::string_view body(dom.data() + at, dom.find("</svg>", at) - at);
    Counts c{count(body, "<g class=\"series\""), count(body, "class=\"limit\""), count(body, "class=\"peak\""),
             attribute(tag, "data-series"), attribute(tag, "data-limits")};
    out[attribute(tag, "data-chart")] = c;
  }
  return out;
}

//! The opening <html ...> tag: where the page's script leaves its marks.
std::string html_tag(const std::string& dom) {
  const auto at = dom.find("<html");
  return at == std::string::npos ? "" : dom.substr(at, dom.find('>', at) - at + 1);
}

struct Want {
  std::size_t series, limits;
};

std::map<std::string, Want> program_charts() {
  // The reference arm's tool reaches axis 2 (|l2 - l3| <= l4): one reach circle, the outer one.
  std::map<std::string, Want> e = {
      {"toolpath", {2, 1}}, {"tool-speed", {1, 1}}, {"timeline", {5, 0}}, {"quantization", {1, 0}}};
  for (const char* joint : {"d1", "theta2", "theta3", "theta4"})
    for (const char* kind : {"position", "velocity", "acceleration"})
      e[std::string("joint-") + joint + "-" + kind] = {1, 2};
  return e;
}

void expect_page(const std::string& dom, const std::vector<std::string>& sections,
                 std::map<std::string, Want> expected) {
  const auto html = html_tag(dom);
  EXPECT_EQ(html.find("data-script-errors"), std::string::npos) << html;
  const auto found = charts(dom);
  EXPECT_NE(html.find("data-report-ready=\"" + std::to_string(found.size()) + "\""), std::string::npos)
      << "the script did not finish wiring every chart: " << html;
  for (const auto& id : sections) EXPECT_NE(dom.find("<section id=\"" + id + "\""), std::string::npos) << id;
  EXPECT_EQ(count(dom, "class=\"report-section\""), sections.size());
  for (const auto& [id, c] : found) {
    ASSERT_TRUE(expected.count(id)) << "unexpected chart " << id;
    EXPECT_EQ(c.series, expected[id].series) << id;
    EXPECT_EQ(c.limits, expected[id].limits) << id;
    EXPECT_EQ(c.declared_series, std::to_string(c.series)) << id;
    EXPECT_EQ(c.declared_limits, std::to_string(c.limits)) << id;
  }
  for (const auto& [id, e] : expected) EXPECT_TRUE(found.count(id)) << "missing chart " << id;
  for (const char* joint : {"d1", "theta2", "theta3", "theta4"})
    EXPECT_EQ(found.at(std::string("joint-") + joint + "-velocity").peaks, 1u) << joint;
}

const std::vector<std::string> kProgramSections = {"provenance", "toolpath", "joints",
                                                   "tool-speed", "timeline", "quantization"};

TEST_F(Browser, EveryGoldenProgramRendersEverySection) {
  for (const char* name :
       {"part-with-hole", "several-objects", "pca_test1-real-photo", "part-with-hole-stop-corners"}) {
    SCOPED_TRACE(name);
    const auto html = path(std::string(name) + ".html");
    report({kSamples + "/golden/" + name + ".jprog", "--robot", kRobot, "-o", html});
    expect_page(dom(html), kProgramSections, program_charts());
    screenshot(html, std::string("report-") + name + ".png", 1800);
  }
}

TEST_F(Browser, AgainstAddsTheOverlayAndWhatDiffFinds) {
  const auto html = path("against.html");
  report({kSamples + "/golden/part-with-hole.jprog", "--robot", kRobot, "--against",
          kSamples + "/golden/part-with-hole-stop-corners.jprog", "-o", html});
  const auto page = dom(html);
  auto sections = kProgramSections;
  sections.push_back("against");
  auto expected = program_charts();
  expected["overlay"] = {2, 1};
  expect_page(page, sections, expected);
  EXPECT_NE(page.find("option plan.corners</td><td>stop</td><td>blend"), std::string::npos);
  EXPECT_NE(page.find("max tool deviation"), std::string::npos);
  screenshot(html, "report-against.png", 1800);
}

TEST_F(Browser, RunLogOfTheSimulatorAndVerifyErrors) {
  const auto program = kSamples + "/golden/part-with-hole.jprog";
  const auto log = path("run.csv");
  const auto [out, status] = shell(std::string(SCARA_EXEC_PATH) + " " + quoted(program) + " --robot " + quoted(kRobot) +
                                   " --sim --approach-fraction 1 --log " + quoted(log));
  ASSERT_EQ(status, 0) << out;
  // A made-up measurement along the drawn path: every 10th pen-down sample, error a slow wave.
  const auto parsed = *formats::load_jprog(program);
  const auto robot = *robot::load_robot_description(kRobot);
  std::string verify = "ring,s_mm,x_mm,y_mm,error_mm\n";
  for (const auto& seg : parsed.body.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    double s_mm = 0;
    robot::ToolPose last = robot::forward_kinematics(robot.links, parsed.body.samples[seg.first_sample].q);
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; i += 10) {
      const auto p = robot::forward_kinematics(robot.links, parsed.body.samples[i].q);
      s_mm += std::hypot(p.x_mm - last.x_mm, p.y_mm - last.y_mm);
      last = p;
      verify += scara::concat(std::to_string(seg.ring), ",", scara::format_fixed(s_mm, 3), ",",
                                scara::format_fixed(p.x_mm, 3), ",", scara::format_fixed(p.y_mm, 3), ",",
                                scara::format_fixed(0.05 + 0.04 * std::sin(s_mm / 15), 4), "\n");
    }
  }
  ASSERT_FALSE(formats::write_file_atomically(path("verify.csv"), verify).has_value());
  const auto html = path("full.html");
  report({program, "--robot", kRobot, "--against", kSamples + "/golden/part-with-hole-stop-corners.jprog", "--log", log,
          "--verify", path("verify.csv"), "-o", html});
  const auto page = dom(html);
  auto sections = kProgramSections;
  sections.insert(sections.end(), {"against", "run-log", "verify"});
  auto expected = program_charts();
  expected["overlay"] = {2, 1};
  for (const char* joint : {"d1", "theta2", "theta3", "theta4"}) expected[std::string("log-") + joint] = {2, 2};
  // The one-period line is drawn only when a cycle came near it: on a quiet machine none does.
  expected["lateness"] = {1, charts(page)["lateness"].limits};
  EXPECT_LE(expected["lateness"].limits, 1u);
  expected["verify-error"] = {1, 0};
  expected["verify-map"] = {2, 0};
  expect_page(page, sections, expected);
  screenshot(html, "report-full.png", 2400);
  fs::copy_file(html, kArtefacts / "report-full.html", fs::copy_options::overwrite_existing);
}

// Synthetic mouse events on the d1 position chart: the read-out names the value under the cursor
// (checked against the program's samples) and the wheel zooms in time only.
TEST_F(Browser, HoverReadsTheValueAndTheWheelZoomsInTime) {
  const auto program_path = kSamples + "/golden/part-with-hole.jprog";
  const auto html = path("hover.html");
  report({program_path, "--robot", kRobot, "-o", html});
  auto text = *formats::read_file(html);
  text.insert(text.rfind("</body>"), R"(<script>
var svg = document.querySelector('svg[data-chart="joint-d1-position"]');
svg.scrollIntoView();
var box = svg.getBoundingClientRect(), at = {clientX: box.left + 72 + 860 * 0.37, clientY: box.top + 100, bubbles: true};
svg.dispatchEvent(new MouseEvent('mousemove', at));
document.documentElement.setAttribute('data-test-readout', document.getElementById('readout').textContent.replace('\n', ' | '));
svg.dispatchEvent(new WheelEvent('wheel', Object.assign({deltaY: -100, cancelable: true}, at)));
document.documentElement.setAttribute('data-test-zoom', svg.querySelector('g.zoom').getAttribute('transform'));
</script>
)");
  ASSERT_FALSE(formats::write_file_atomically(html, text).has_value());
  const auto tag = html_tag(dom(html));
  EXPECT_EQ(tag.find("data-script-errors"), std::string::npos) << tag;
  const auto readout = attribute(tag, "data-test-readout");  // "8.133 s | d1: 7.500 mm"
  RecordProperty("readout", readout);
  double t_s = 0, d1_mm = 0;
  ASSERT_EQ(std::sscanf(readout.c_str(), "%lf s | d1: %lf mm", &t_s, &d1_mm), 2) << readout;
  const auto program = *formats::load_jprog(program_path);
  const double duration = program.body.samples.back().t_s;
  EXPECT_NEAR(t_s, 0.37 * duration, 0.05 * duration);
  const auto& nearest = program.body.samples[static_cast<std::size_t>(std::lround(t_s / program.body.period_s))];
  EXPECT_NEAR(d1_mm, nearest.q.d1_mm, 0.15) << readout;  // within a pixel column of the cursor
  const auto zoom = attribute(tag, "data-test-zoom");
  EXPECT_NE(zoom.find("scale(1.25,1)"), std::string::npos) << zoom;
}

TEST_F(Browser, AScriptErrorIsSeenInTheDom) {
  const auto html = path("broken.html");
  report({kSamples + "/golden/part-with-hole.jprog", "-o", html});
  auto text = *formats::read_file(html);
  text.insert(text.rfind("</body>"), "<script>no_such_function();</script>\n");
  ASSERT_FALSE(formats::write_file_atomically(html, text).has_value());
  EXPECT_NE(html_tag(dom(html)).find("data-script-errors=\"Uncaught ReferenceError: no_such_function"),
            std::string::npos);
}

}  // namespace
}  // namespace scara::compiler::cli
