// CALIB.yaml and CAMERA.yaml: deterministic writers and strict readers (yaml-cpp).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "formats/atomic_file.hpp"
#include "base/number_text.hpp"
#include "base/yaml_document.hpp"

namespace scara::compiler {
namespace {

using scara::format_shortest;

constexpr const char* kCalibrationFormat = "scara-calibration/1";
constexpr const char* kCameraFormat = "scara-camera/1";
constexpr std::size_t kMaxFileBytes = 1 << 20;  // a real file has a few hundred bytes

struct YamlError {
  std::string message;
};

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

[[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message) {
  throw YamlError{"line " + std::to_string(line_of(at)) + ", key '" + key + "': " + message};
}

// The top-level mapping with its keys checked: no unknown, no repeated, all required present.
std::map<std::string, YAML::Node> keys_of(const YAML::Node& root, const std::set<std::string>& required,
                                          const std::set<std::string>& optional) {
  if (!root.IsMap()) throw YamlError{"line " + std::to_string(line_of(root)) + ": the file must be a mapping of keys"};
  std::map<std::string, YAML::Node> keys;
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (!required.count(key) && !optional.count(key)) fail(entry.first, key, "unknown key");
    if (keys.count(key)) fail(entry.first, key, "appears twice");
    keys.emplace(key, entry.second);
  }
  for (const std::string& key : required)
    if (!keys.count(key)) fail(root, key, "missing");
  return keys;
}

double number(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(node, key, "must be a number");
  const std::string& text = node.Scalar();
  const std::optional<double> v = scara::parse_number(text);
  if (!v) fail(node, key, "'" + text + "' is not a finite number");
  return *v;
}

int integer(const YAML::Node& node, const std::string& key, int min_value) {
  const double v = number(node, key);
  if (v != std::floor(v) || v < min_value || v > 1e9)
    fail(node, key, "must be an integer >= " + std::to_string(min_value));
  return static_cast<int>(v);
}

std::string text(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(node, key, "must be a text");
  return node.Scalar();
}

std::vector<double> number_list(const YAML::Node& node, const std::string& key, std::size_t size) {
  if (!node.IsSequence() || node.size() != size)
    fail(node, key, "must be a list of " + std::to_string(size) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < size; ++i) out.push_back(number(node[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

template <class T, class F>
Expected<T, std::string> parse_with(const std::string& yaml_text, F&& parse) {
  if (yaml_text.size() > kMaxFileBytes) return Unexpected(std::string("larger than 1 MiB, not a calibration file"));
  try {
    const scara::YamlDocument document = scara::load_yaml_document(yaml_text);
    if (document.second_line > 0) return Unexpected("line " + std::to_string(document.second_line) + ": a second YAML document");
    return parse(document.root);
  } catch (const YamlError& e) {
    return Unexpected(e.message);
  } catch (const YAML::Exception& e) {
    return Unexpected("line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Expected<std::string, std::string> read_text(const std::string& path) {
  if (auto why = formats::unreadable_reason(path)) return Unexpected(path + ": cannot read: " + *why);
  auto text = formats::read_file(path, kMaxFileBytes);
  if (!text) return Unexpected(path + ": cannot open");
  if (text->size() > kMaxFileBytes) return Unexpected(path + ": larger than 1 MiB, not a calibration file");
  return std::move(*text);
}

}  // namespace

std::string calibration_yaml(const Calibration& c) {
  std::string out = "# scara-calib plane calibration: undistorted image px -> robot base frame mm\n";
  out += "format: " + std::string(kCalibrationFormat) + "\n";
  out += "model: " + std::string(to_string(c.model)) + "\n";
  out += "# [x_mm*w, y_mm*w, w] = px_to_mm * [x_px, y_px, 1], row-major\n";
  out += "px_to_mm:\n";
  for (int r = 0; r < 3; ++r) {
    out += "  - [";
    for (int col = 0; col < 3; ++col) {
      if (col) out += ", ";
      out += format_shortest(c.px_to_mm[static_cast<std::size_t>(3 * r + col)]);
    }
    out += "]\n";
  }
  if (c.paper) {
    out += "# paper model: x_mm = m*y_px + n, y_mm = k*x_px + l\n";
    out += "m: " + format_shortest(c.paper->m) + "\n";
    out += "n: " + format_shortest(c.paper->n) + "\n";
    out += "k: " + format_shortest(c.paper->k) + "\n";
    out += "l: " + format_shortest(c.paper->l) + "\n";
  }
  out += "points: " + std::to_string(c.point_count) + "\n";
  out += "rms_mm: " + format_shortest(c.rms_mm) + "\n";
  out += "max_mm: " + format_shortest(c.max_mm) + "\n";
  if (c.loo_rms_mm) out += "loo_rms_mm: " + format_shortest(*c.loo_rms_mm) + "\n";
  if (c.loo_max_mm) out += "loo_max_mm: " + format_shortest(*c.loo_max_mm) + "\n";
  if (c.area_mm) {
    out += "# the area the points cover, x0, y0, x1, y1 mm: scara-cc notes a part outside it\n";
    out += "area_mm: [" + format_shortest((*c.area_mm)[0]) + ", " + format_shortest((*c.area_mm)[1]) + ", " +
           format_shortest((*c.area_mm)[2]) + ", " + format_shortest((*c.area_mm)[3]) + "]\n";
  }
  if (c.image_width_px && c.image_height_px) {
    out += "# the photo the points came from: scara-cc and scara-verify refuse a photo of another size\n";
    out += "image_width_px: " + std::to_string(*c.image_width_px) + "\n";
    out += "image_height_px: " + std::to_string(*c.image_height_px) + "\n";
  }
  return out;
}

Expected<Calibration, std::string> parse_calibration_yaml(const std::string& yaml_text) {
  return parse_with<Calibration>(yaml_text, [](const YAML::Node& root) {
    auto keys = keys_of(root, {"format", "model", "px_to_mm", "points", "rms_mm", "max_mm"},
                        {"m", "n", "k", "l", "loo_rms_mm", "loo_max_mm", "image_width_px", "image_height_px", "area_mm"});
    Calibration c;
    if (text(keys["format"], "format") != kCalibrationFormat)
      fail(keys["format"], "format", std::string("must be ") + kCalibrationFormat);
    const auto model = plane_model_from_string(text(keys["model"], "model"));
    if (!model) fail(keys["model"], "model", "must be paper, affine or homography");
    c.model = *model;
    const YAML::Node& rows = keys["px_to_mm"];
    if (!rows.IsSequence() || rows.size() != 3) fail(rows, "px_to_mm", "must be a list of three rows");
    for (std::size_t r = 0; r < 3; ++r) {
      const auto row = number_list(rows[r], "px_to_mm[" + std::to_string(r) + "]", 3);
      for (std::size_t col = 0; col < 3; ++col) c.px_to_mm[3 * r + col] = row[col];
    }
    const auto& h = c.px_to_mm;
    if (c.model != PlaneModel::kHomography && !(h[6] == 0 && h[7] == 0 && h[8] == 1))
      fail(rows, "px_to_mm", std::string("the last row of an ") + to_string(c.model) + " map must be [0, 0, 1]");
    if (is_singular(h)) fail(rows, "px_to_mm", "the matrix is singular");
    c.point_count = integer(keys["points"], "points", 0);
    c.rms_mm = number(keys["rms_mm"], "rms_mm");
    c.max_mm = number(keys["max_mm"], "max_mm");
    if (c.rms_mm < 0) fail(keys["rms_mm"], "rms_mm", "must be >= 0");
    if (c.max_mm < 0) fail(keys["max_mm"], "max_mm", "must be >= 0");
    if (keys.count("loo_rms_mm")) c.loo_rms_mm = number(keys["loo_rms_mm"], "loo_rms_mm");
    if (keys.count("loo_max_mm")) c.loo_max_mm = number(keys["loo_max_mm"], "loo_max_mm");
    if (keys.count("image_width_px") != keys.count("image_height_px"))
      fail(root, keys.count("image_width_px") ? "image_height_px" : "image_width_px", "missing (the image size needs both)");
    if (keys.count("area_mm")) {
      const auto a = number_list(keys["area_mm"], "area_mm", 4);
      if (!(a[0] < a[2] && a[1] < a[3])) fail(keys["area_mm"], "area_mm", "must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1");
      c.area_mm = std::array<double, 4>{a[0], a[1], a[2], a[3]};
    }
    if (keys.count("image_width_px")) {
      c.image_width_px = integer(keys["image_width_px"], "image_width_px", 1);
      c.image_height_px = integer(keys["image_height_px"], "image_height_px", 1);
    }
    const int paper_keys = static_cast<int>(keys.count("m") + keys.count("n") + keys.count("k") + keys.count("l"));
    if (c.model == PlaneModel::kPaper) {
      for (const char* key : {"m", "n", "k", "l"})
        if (!keys.count(key)) fail(root, key, "missing (the paper model needs m, n, k and l)");
      PaperCoefficients p{number(keys["m"], "m"), number(keys["n"], "n"), number(keys["k"], "k"), number(keys["l"], "l")};
      if (!(close(h[0], 0) && close(h[1], p.m) && close(h[2], p.n) && close(h[3], p.k) && close(h[4], 0) &&
            close(h[5], p.l)))
        fail(rows, "px_to_mm", "does not match m, n, k, l: it must be [[0, m, n], [k, 0, l], [0, 0, 1]]");
      c.paper = p;
    } else if (paper_keys > 0) {
      fail(root, "m", std::string("m, n, k, l belong to the paper model only, not ") + to_string(c.model));
    }
    return Expected<Calibration, std::string>(c);
  });
}

Expected<Calibration, std::string> load_calibration(const std::string& path) {
  auto contents = read_text(path);
  if (!contents) return Unexpected(contents.error());
  auto c = parse_calibration_yaml(*contents);
  if (!c) return Unexpected(path + ": " + c.error());
  return c;
}

std::string camera_yaml(const CameraModel& m) {
  std::string out = "# scara-calib camera model: pinhole with Brown-Conrady distortion (OpenCV)\n";
  out += "format: " + std::string(kCameraFormat) + "\n";
  out += "image_width_px: " + std::to_string(m.image_width_px) + "\n";
  out += "image_height_px: " + std::to_string(m.image_height_px) + "\n";
  out += "fx_px: " + format_shortest(m.fx_px) + "\n";
  out += "fy_px: " + format_shortest(m.fy_px) + "\n";
  out += "cx_px: " + format_shortest(m.cx_px) + "\n";
  out += "cy_px: " + format_shortest(m.cy_px) + "\n";
  out += "# k1, k2, p1, p2, k3\n";
  out += "distortion: [";
  for (std::size_t i = 0; i < m.distortion.size(); ++i) {
    if (i) out += ", ";
    out += format_shortest(m.distortion[i]);
  }
  out += "]\n";
  out += "rms_px: " + format_shortest(m.rms_px) + "\n";
  out += "images: " + std::to_string(m.image_count) + "\n";
  out += "# tone curve of the photos: srgb | linear | gamma G\n";
  out += "tone: " + tone_text(m.tone) + "\n";
  return out;
}

Expected<CameraModel, std::string> parse_camera_yaml(const std::string& yaml_text) {
  return parse_with<CameraModel>(yaml_text, [](const YAML::Node& root) {
    auto keys = keys_of(root,
                        {"format", "image_width_px", "image_height_px", "fx_px", "fy_px", "cx_px", "cy_px",
                         "distortion", "rms_px", "images"},
                        {"tone"});
    if (text(keys["format"], "format") != kCameraFormat)
      fail(keys["format"], "format", std::string("must be ") + kCameraFormat);
    CameraModel m;
    m.image_width_px = integer(keys["image_width_px"], "image_width_px", 1);
    m.image_height_px = integer(keys["image_height_px"], "image_height_px", 1);
    m.fx_px = number(keys["fx_px"], "fx_px");
    m.fy_px = number(keys["fy_px"], "fy_px");
    if (m.fx_px <= 0) fail(keys["fx_px"], "fx_px", "must be > 0");
    if (m.fy_px <= 0) fail(keys["fy_px"], "fy_px", "must be > 0");
    if (m.image_width_px > 100000 || m.image_height_px > 100000)
      fail(root, "image_width_px", "an image over 100000 px a side is no camera's");
    const double largest_side = std::max(m.image_width_px, m.image_height_px);
    if (m.fx_px > 1000 * largest_side) fail(keys["fx_px"], "fx_px", "over 1000 times the image size: no lens");
    if (m.fy_px > 1000 * largest_side) fail(keys["fy_px"], "fy_px", "over 1000 times the image size: no lens");
    m.cx_px = number(keys["cx_px"], "cx_px");
    m.cy_px = number(keys["cy_px"], "cy_px");
    if (m.cx_px < 0 || m.cx_px > m.image_width_px) fail(keys["cx_px"], "cx_px", "must lie inside the image (0..image_width_px)");
    if (m.cy_px < 0 || m.cy_px > m.image_height_px) fail(keys["cy_px"], "cy_px", "must lie inside the image (0..image_height_px)");
    const auto d = number_list(keys["distortion"], "distortion", 5);
    // Brown-Conrady coefficients of real lenses stay within a few units (radial) and well below
    // 1 (tangential); beyond these the model does not converge and undistortion is meaningless.
    constexpr double kMaxRadial = 100, kMaxTangential = 1;
    for (std::size_t i = 0; i < 5; ++i) {
      const bool tangential = i == 2 || i == 3;
      if (std::abs(d[i]) > (tangential ? kMaxTangential : kMaxRadial))
        fail(keys["distortion"], "distortion[" + std::to_string(i) + "]",
             std::string("beyond ") + (tangential ? "1 for a tangential" : "100 for a radial") + " coefficient");
      m.distortion[i] = d[i];
    }
    m.rms_px = number(keys["rms_px"], "rms_px");
    m.image_count = integer(keys["images"], "images", 0);
    if (keys.count("tone")) {
      const auto tone = parse_tone(text(keys["tone"], "tone"));
      if (!tone) fail(keys["tone"], "tone", tone.error());
      m.tone = *tone;
    }
    return Expected<CameraModel, std::string>(m);
  });
}

Expected<CameraModel, std::string> load_camera(const std::string& path) {
  auto contents = read_text(path);
  if (!contents) return Unexpected(contents.error());
  auto m = parse_camera_yaml(*contents);
  if (!m) return Unexpected(path + ": " + m.error());
  return m;
}

}  // namespace scara::compiler
