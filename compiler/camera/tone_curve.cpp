// Tone curves and linear photos (see tone_curve.hpp).
#include "compiler/camera/tone_curve.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "base/number_text.hpp"

namespace scara::compiler {

double ToneCurve::to_linear(double e) const {
  e = std::clamp(e, 0.0, 1.0);
  switch (kind) {
    case Kind::kLinear: return e;
    case Kind::kGamma: return std::pow(e, gamma);
    case Kind::kSrgb: break;
  }
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

double ToneCurve::to_encoded(double l) const {
  l = std::clamp(l, 0.0, 1.0);
  switch (kind) {
    case Kind::kLinear: return l;
    case Kind::kGamma: return std::pow(l, 1 / gamma);
    case Kind::kSrgb: break;
  }
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

std::string tone_text(const ToneCurve& tone) {
  switch (tone.kind) {
    case ToneCurve::Kind::kLinear: return "linear";
    case ToneCurve::Kind::kGamma: return "gamma " + scara::format_shortest(tone.gamma);
    case ToneCurve::Kind::kSrgb: break;
  }
  return "srgb";
}

Expected<ToneCurve, std::string> parse_tone(std::string_view text) {
  const std::string allowed = "srgb, linear or gamma G (G from 1 to 4)";
  if (text == "srgb") return ToneCurve{};
  if (text == "linear") return ToneCurve{ToneCurve::Kind::kLinear, 1};
  if (text.starts_with("gamma ")) {
    const auto g = scara::parse_number(text.substr(6));
    if (g && *g >= 1 && *g <= 4) return ToneCurve{ToneCurve::Kind::kGamma, *g};
    return Unexpected("tone '" + std::string(text) + "': the gamma must be a number from 1 to 4");
  }
  return Unexpected("tone '" + std::string(text) + "' is none of " + allowed);
}

cv::Mat linear_photo(const cv::Mat& decoded, const ToneCurve& tone) {
  if (tone.kind == ToneCurve::Kind::kLinear || decoded.depth() != CV_8U) return decoded;
  std::array<std::uint16_t, 256> table{};
  for (int v = 0; v < 256; ++v)
    table[static_cast<std::size_t>(v)] = static_cast<std::uint16_t>(std::lround(65535 * tone.to_linear(v / 255.0)));
  cv::Mat out(decoded.size(), CV_MAKETYPE(CV_16U, decoded.channels()));
  const int values = decoded.cols * decoded.channels();
  for (int y = 0; y < decoded.rows; ++y) {
    const std::uint8_t* in = decoded.ptr<std::uint8_t>(y);
    std::uint16_t* o = out.ptr<std::uint16_t>(y);
    for (int i = 0; i < values; ++i) o[i] = table[in[i]];
  }
  return out;
}

}  // namespace scara::compiler
