#include "compiler/cli/scara_cc.hpp"

#include <boost/program_options.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "compiler/cli/batch.hpp"
#include "compiler/cli/compile_job.hpp"
#include "compiler/generator.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace scara::compiler::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;
using scara::concat;
using scara::format_fixed;

namespace {

constexpr const char* kUsage =
    "usage: scara-cc PHOTO -o PART.jprog --robot R.yaml --calib C.yaml [--camera CAM.yaml] [options]\n"
    "       scara-cc PHOTO... -O OUTDIR/ --robot R.yaml --calib C.yaml [options]   (batch, all cores)\n";

constexpr const char* kExitCodes =
    "exit codes: 0 ok; 2 usage; 3 unreadable or malformed input (photo, robot, calibration, camera,\n"
    "config); 4 nothing found in the photo; 5 out of reach or a joint limit; 6 the program failed\n"
    "validation; 7 an output could not be written; 70 internal error. A batch exits with the code of\n"
    "the first photo that failed (0 when none did).\n"
    "Outputs are written atomically: a failed compile never leaves a partial file or changes an existing one.\n";

//! Unit and meaning of each planning option (keys of plan_option_keys()).
const std::map<std::string, std::string>& plan_option_help() {
  static const std::map<std::string, std::string> help = {
      {"feed", "tool speed limit while drawing, (0, 1000] mm/s (a program has at most 2 million samples)"},
      {"tol", "allowed deviation from the outline (corner blending + sampling), 0.001..10 mm"},
      {"period-ms", "sample period, ms"},
      {"phi", "tool orientation: 'auto' or a constant, deg"},
      {"phi-tol", "orientation freedom per sample for the tick choice, deg (0: off)"},
      {"elbow", "elbow branch: pos | neg | auto"},
      {"place", "placement DX_MM,DY_MM[,ROT_DEG]: shift in mm, rotation in deg about the outlines' centroid"},
      {"scale", "uniform scale about the outlines' centroid, 0.01..100"},
      {"tool-radius", "tool radius offset, outward on outer rings, inward on holes, mm (0: a pen)"},
      {"draw-z", "d1 while drawing, mm (default: robot pen.draw_z_mm, else d1 min + 25 % of its range)"},
      {"travel-z", "d1 while travelling, mm (default: robot pen.travel_z_mm, else draw-z + min(3 mm, 25 % of the range))"},
      {"clearance-mm", "height above draw-z where the pen clears the paper, mm (default: robot pen.clearance_mm, else min(1 mm, travel-z - draw-z))"},
      {"low-travel", "pen-up moves over clear paper (1 mm + tool radius from every drawn ring) rise only as high as is fastest, the last lift to the clearance: on | off (always travel-z)"},
      {"corners", "corners: stop | blend (arcs within --tol)"},
      {"order", "ring order: on (shortest pen-up time, passing over drawn rings counted) | off (input order)"},
  };
  return help;
}

struct Usage {
  std::string message;
};

constexpr std::size_t kMaxConfigBytes = 64 * 1024;  // a real config has a few lines
constexpr std::int64_t kMaxJobs = 1024;

//! The line of the first byte that is no text (a control character other than tab, CR, LF).
std::optional<std::int64_t> control_byte_line(std::string_view text) {
  std::int64_t line = 1;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') ++line;
    else if ((u < 0x20 && c != '\t' && c != '\r') || u == 0x7f) return line;
  }
  return std::nullopt;
}

po::options_description general_options() {
  po::options_description o("options");
  o.add_options()
      ("help,h", "this help")
      ("photo", po::value<std::vector<std::string>>()->composing(), "photo file(s) (JPEG, PNG, ...)")
      ("output,o", po::value<std::string>(), "output file for one photo ('-': stdout)")
      ("output-dir,O", po::value<std::string>(), "output folder for a batch: NAME.jprog (or .contours.csv / .toolpath.csv) per photo")
      ("robot", po::value<std::string>(), "robot description YAML (required)")
      ("calib", po::value<std::string>(), "plane calibration CALIB.yaml (required; from scara-calib)")
      ("camera", po::value<std::string>(), "lens model CAMERA.yaml (default: none, no undistortion)")
      ("tone", po::value<std::string>(), "the photos' tone curve: srgb | linear | 'gamma G' (default: the camera file's, else srgb, what webcams deliver)")
      ("config", po::value<std::string>(), "read these same options from FILE (KEY = VALUE lines; paths relative to FILE); the command line wins")
      ("emit", po::value<std::string>()->default_value("program"), "stop after a stage: contours (CSV, mm) | toolpath (CSV, mm) | program (JPROG)")
      ("preview", po::value<std::vector<std::string>>()->composing(), "write a preview FILE.svg or FILE.png (repeatable; batch: 'svg' or 'png' for OUTDIR/NAME.preview.EXT)")
      ("timings", po::bool_switch(), "print the time of each stage to stderr (ms)")
      ("report", po::bool_switch(), "print the planner's report to stderr")
      ("note", po::value<std::vector<std::string>>()->composing(), "a note line for the program header (repeatable)")
      ("jobs,j", po::value<std::string>()->default_value("0"), "batch: parallel compiles, 0..1024 (0: every core)")
      ("outline", po::value<std::string>(), "vision: subpixel | harris | centerline (line art: one stroke along every thin dark line, drawn once); the same as --vision outline=MODE")
      ("threshold", po::value<std::string>(), "vision: paper | hls:H0-H1,S0-S1,L0-L1 | grey:T | otsu | auto | adaptive[:BLOCK,C], each optionally ',light' (default: auto)")
      ("vision", po::value<std::vector<std::string>>()->composing(), "vision: KEY=VALUE (repeatable; keys and defaults below)");
  return o;
}

po::options_description plan_options_description() {
  po::options_description o("planning options (defaults in brackets)");
  robot::RobotDescription no_robot;
  std::map<std::string, std::string> defaults;
  for (const auto& [key, value] : canonical_plan_options(PlanOptions{}, no_robot)) defaults[key] = value;
  for (const auto& key : plan_option_keys()) {
    const auto help = plan_option_help().find(key);
    std::string text = help == plan_option_help().end() ? "see compiler/planning/plan.hpp" : help->second;
    if (key != "draw-z" && key != "travel-z" && key != "clearance-mm" && defaults.count(key)) text += concat(" [", defaults[key], "]");
    o.add_options()(key.c_str(), po::value<std::string>(), text.c_str());
  }
  return o;
}

std::string vision_keys_help() {
  std::string text = "vision keys (--vision KEY=VALUE), units in the names, defaults after '=':\n ";
  std::size_t column = 1;
  for (const auto& [key, value] : vision_options_text(VisionOptions{})) {
    const std::string item = concat(" ", key, "=", value);
    if (column + item.size() > 100) {
      text += "\n ";
      column = 1;
    }
    text += item;
    column += item.size();
  }
  return text + "\n";
}

struct Run {
  std::vector<std::string> photos;
  std::string output, output_dir;
  std::vector<std::string> previews;
  bool timings = false, report = false;
  unsigned jobs = 0;
  CompileSettings settings;
};

//! The option's value, with paths from a config file made relative to that file.
std::string path_option(const po::variables_map& vm, const std::string& key, const std::map<std::string, fs::path>& base) {
  const std::string value = vm[key].as<std::string>();
  const auto it = base.find(key);
  if (it == base.end() || fs::path(value).is_absolute()) return value;
  return (it->second / value).lexically_normal().string();
}

int input_failure(std::ostream& err, const std::string& message) {
  err << "scara-cc: " << message << "\n";
  return kExitBadInput;
}

std::string stem_output(const std::string& dir, const std::string& photo, EmitStage emit) {
  const std::string stem = fs::path(photo).stem().string();
  const char* ext = emit == EmitStage::program ? ".jprog" : emit == EmitStage::toolpath ? ".toolpath.csv" : ".contours.csv";
  return (fs::path(dir) / concat(stem, ext)).string();
}

//! Every file the compile reads: photos, robot, calibration, camera, config.
std::vector<std::string> input_paths(const po::variables_map& vm, const std::map<std::string, fs::path>& base) {
  std::vector<std::string> inputs = vm["photo"].as<std::vector<std::string>>();
  for (const auto& key : {"robot", "calib", "camera"})
    if (vm.count(key)) inputs.push_back(path_option(vm, key, base));
  if (vm.count("config")) inputs.push_back(vm["config"].as<std::string>());
  return inputs;
}

//! Every file the compile would write, in the order written.
std::vector<std::string> output_paths(const Run& r) {
  std::vector<std::string> outputs;
  const bool batch = !r.output_dir.empty();
  for (const auto& photo : batch ? r.photos : std::vector<std::string>{r.photos.front()}) {
    outputs.push_back(batch ? stem_output(r.output_dir, photo, r.settings.emit) : r.output);
    for (const auto& p : r.previews)
      outputs.push_back(batch ? (fs::path(r.output_dir) / concat(fs::path(photo).stem().string(), ".preview.", p)).string() : p);
  }
  return outputs;
}

void print_timings(std::ostream& err, const std::string& photo, const StageTimings& t) {
  err << "timings " << photo << ": read " << format_fixed(t.read_ms, 1) << " ms, vision " << format_fixed(t.vision_ms, 1)
      << " ms, plan " << format_fixed(t.plan_ms, 1) << " ms, write " << format_fixed(t.write_ms, 1) << " ms, preview "
      << format_fixed(t.preview_ms, 1) << " ms, total "
      << format_fixed(t.read_ms + t.vision_ms + t.plan_ms + t.write_ms + t.preview_ms, 1) << " ms\n";
}

//! Writes the outputs of one outcome; returns the exit code.
int write_outcome(const CompileOutcome& outcome, const std::string& output, const std::vector<std::string>& previews,
                  std::ostream& out, std::ostream& err) {
  // The output first: a preview is of a written program only.
  if (output == "-") {
    out << outcome.output;
  } else if (auto e = formats::write_file_atomically(output, outcome.output)) {
    err << "scara-cc: " << *e << "\n";
    return kExitOutput;
  }
  for (const auto& preview : previews) {
    const bool png = fs::path(preview).extension() == ".png";
    if (auto e = formats::write_file_atomically(preview, png ? outcome.png_preview : outcome.svg_preview)) {
      err << "scara-cc: " << *e << "\n";
      return kExitOutput;
    }
  }
  return kExitOk;
}

int run(const Run& r, std::ostream& out, std::ostream& err) {
  const auto wall_start = std::chrono::steady_clock::now();
  const bool batch = !r.output_dir.empty();
  const auto outcomes = compile_all(r.photos, r.settings, batch ? r.jobs : 1);
  int status = kExitOk;
  int failures = 0;
  for (std::size_t i = 0; i < r.photos.size(); ++i) {
    const auto& o = outcomes[i];
    for (const auto& n : o.notes) err << "scara-cc: " << r.photos[i] << ": note, nothing to do: " << n << "\n";
    for (const auto& c : o.checks) err << "scara-cc: " << r.photos[i] << ": check the preview: " << c << "\n";
    if (r.report && !o.plan_report.empty()) err << o.plan_report;
    if (r.timings && o.timings.read_ms > 0) print_timings(err, r.photos[i], o.timings);
    int code = o.exit_code;
    if (code != kExitOk) {
      err << "scara-cc: " << o.error << "\n";
    } else {
      const std::string target = batch ? stem_output(r.output_dir, r.photos[i], r.settings.emit) : r.output;
      std::vector<std::string> previews;
      for (const auto& p : r.previews)
        previews.push_back(batch ? (fs::path(r.output_dir) / concat(fs::path(r.photos[i]).stem().string(), ".preview.", p)).string() : p);
      code = write_outcome(o, target, previews, out, err);
      if (batch && code == kExitOk) err << "scara-cc: " << r.photos[i] << " -> " << target << "\n";
    }
    if (code != kExitOk) {
      ++failures;
      if (status == kExitOk) status = code;
    }
  }
  if (batch) {
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    err << "scara-cc: " << r.photos.size() - static_cast<std::size_t>(failures) << " of " << r.photos.size()
        << " photos compiled, " << failures << " failed";
    if (r.timings) err << "; " << format_fixed(wall_s, 3) << " s, " << format_fixed(static_cast<double>(r.photos.size()) / wall_s, 2) << " photos/s";
    err << "\n";
  }
  return status;
}

}  // namespace

int run_scara_cc(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  auto options = general_options();
  const auto plan_desc = plan_options_description();
  options.add(plan_desc);
  po::positional_options_description positional;
  positional.add("photo", -1);
  po::variables_map vm;
  std::map<std::string, fs::path> config_base;  // option -> folder of the config file that gave it
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-cc: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), vm);
    if (vm.count("help")) {
      out << kUsage << "\n" << options << "\n" << vision_keys_help() << "\n" << kExitCodes;
      return kExitOk;
    }
    if (vm.count("config")) {
      const std::string config = vm["config"].as<std::string>();
      if (auto why = formats::unreadable_reason(config)) return input_failure(err, concat(config, ": cannot read the config file: ", *why));
      const auto text = formats::read_file(config, kMaxConfigBytes);
      if (!text) return input_failure(err, concat(config, ": cannot read the config file"));
      if (text->size() > kMaxConfigBytes) return input_failure(err, concat(config, ": larger than 64 KiB, not a config file"));
      if (auto where = control_byte_line(*text))
        return input_failure(err, concat(config, ":", std::to_string(*where), ": a control byte: not a text file (not echoed)"));
      if (has_option_placeholder(*text))
        return input_failure(err, concat(config, ": holds a %name% sequence, which the option parser cannot report on"));
      std::istringstream in(*text);
      const auto parsed = po::parse_config_file(in, options);
      for (const auto& option : parsed.options)  // as on the command line: an empty value is no value
        for (const auto& value : option.value)
          if (value.empty()) throw Usage{concat(config, ": ", option.string_key, " has an empty value")};
      po::variables_map from_file;
      po::store(parsed, from_file);
      if (from_file.count("config")) throw Usage{concat(config, ": a config file cannot name another config")};
      for (const auto& key : {"robot", "calib", "camera"})
        if (from_file.count(key) && !vm.count(key)) config_base[key] = fs::path(config).parent_path();
      po::store(parsed, vm);
    }
    po::notify(vm);
  } catch (const po::error& e) {
    err << "scara-cc: " << e.what() << "\n" << kUsage << "(scara-cc --help lists every option)\n";
    return kExitUsage;
  } catch (const Usage& u) {
    err << "scara-cc: " << u.message << "\n";
    return kExitUsage;
  }

  Run r;
  std::optional<ToneCurve> tone;
  try {
    if (!vm.count("photo")) throw Usage{"no photo given"};
    r.photos = vm["photo"].as<std::vector<std::string>>();
    if (!vm.count("robot")) throw Usage{"--robot R.yaml is required (a program compiled for the wrong arm is dangerous)"};
    if (!vm.count("calib")) throw Usage{"--calib C.yaml is required (pixels become millimetres only through it)"};
    if (vm.count("output") == vm.count("output-dir")) throw Usage{"give exactly one of -o FILE (one photo) or -O OUTDIR (batch)"};
    if (vm.count("output")) {
      r.output = vm["output"].as<std::string>();
      if (r.output.empty()) throw Usage{"-o: an empty file name ('-' is the standard output)"};
      if (r.photos.size() != 1) throw Usage{"-o takes one photo; use -O OUTDIR for several"};
    } else {
      r.output_dir = vm["output-dir"].as<std::string>();
      if (!fs::is_directory(r.output_dir)) throw Usage{concat(r.output_dir, ": -O needs an existing folder")};
      std::set<std::string> stems;
      for (const auto& p : r.photos)
        if (!stems.insert(fs::path(p).stem().string()).second)
          throw Usage{concat("two photos share the name '", fs::path(p).stem().string(), "': their outputs would collide")};
    }
    const std::string emit = vm["emit"].as<std::string>();
    if (emit == "contours") r.settings.emit = EmitStage::contours;
    else if (emit == "toolpath") r.settings.emit = EmitStage::toolpath;
    else if (emit == "program") r.settings.emit = EmitStage::program;
    else throw Usage{concat("--emit: '", emit, "' is not contours, toolpath or program")};
    if (vm.count("preview")) r.previews = vm["preview"].as<std::vector<std::string>>();
    for (const auto& p : r.previews) {
      const std::string ext = r.output_dir.empty() ? fs::path(p).extension().string() : concat(".", p);
      if (ext != ".svg" && ext != ".png")
        throw Usage{concat("--preview: '", p, r.output_dir.empty() ? "' must end in .svg or .png" : "' must be svg or png in batch mode")};
      (ext == ".svg" ? r.settings.want_svg_preview : r.settings.want_png_preview) = true;
    }
    r.timings = vm["timings"].as<bool>();
    r.report = vm["report"].as<bool>();
    const auto jobs = scara::parse_int(vm["jobs"].as<std::string>(), 0, kMaxJobs);
    if (!jobs) throw Usage{concat("--jobs: '", vm["jobs"].as<std::string>(), "' is not a whole number within 0..", std::to_string(kMaxJobs))};
    r.jobs = static_cast<unsigned>(*jobs);
    if (vm.count("note")) r.settings.notes = vm["note"].as<std::vector<std::string>>();
    for (const auto& note : r.settings.notes)
      if (auto e = formats::header_text_problem("note", note)) throw Usage{concat("--", *e)};
    if (vm.count("tone")) {
      auto parsed = parse_tone(vm["tone"].as<std::string>());
      if (!parsed) throw Usage{concat("--", parsed.error())};
      tone = *parsed;
    }
    if (vm.count("threshold"))
      if (auto e = set_vision_option(r.settings.vision, "threshold", vm["threshold"].as<std::string>()))
        throw Usage{concat("--", e->describe())};
    if (vm.count("outline"))
      if (auto e = set_vision_option(r.settings.vision, "outline", vm["outline"].as<std::string>()))
        throw Usage{concat("--", e->describe())};
    if (vm.count("vision"))
      for (std::set<std::string> given; const auto& kv : vm["vision"].as<std::vector<std::string>>()) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw Usage{concat("--vision: '", kv, "' is not KEY=VALUE")};
        // One value per setting, as for every other option: a second one would silently win.
        const std::string key = kv.substr(0, eq);
        if ((key == "threshold" || key == "outline") && vm.count(key))
          throw Usage{concat("--", key, " and --vision ", key, "= both given: give one")};
        if (!given.insert(key).second) throw Usage{concat("--vision ", key, "= given twice: give one")};
        if (auto e = set_vision_option(r.settings.vision, kv.substr(0, eq), kv.substr(eq + 1)))
          throw Usage{concat("--vision ", e->describe())};
      }
    for (const auto& key : plan_option_keys())
      if (vm.count(key))
        if (auto e = set_plan_option(r.settings.plan, key, vm[key].as<std::string>())) throw Usage{concat("--", e->describe())};
    if (auto collision = formats::output_collision(input_paths(vm, config_base), output_paths(r))) throw Usage{*collision};
  } catch (const Usage& u) {
    err << "scara-cc: " << u.message << "\n";
    return kExitUsage;
  }

  auto robot = robot::load_robot_description(path_option(vm, "robot", config_base));
  if (!robot) return input_failure(err, robot.error().describe());
  r.settings.robot = std::move(*robot);
  const auto calib_path = path_option(vm, "calib", config_base);
  auto calibration = load_calibration(calib_path);
  if (!calibration) return input_failure(err, calibration.error());
  r.settings.calibration = std::move(*calibration);
  if (vm.count("camera")) {
    const auto camera_path = path_option(vm, "camera", config_base);
    auto camera = load_camera(camera_path);
    if (!camera) return input_failure(err, camera.error());
    r.settings.camera = std::move(*camera);
  }
  r.settings.tone = tone ? *tone : r.settings.camera ? r.settings.camera->tone : ToneCurve{};
  return run(r, out, err);
}

}  // namespace scara::compiler::cli
