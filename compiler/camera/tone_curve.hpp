#pragma once
// The camera's tone curve: how the sensor's linear light became the photo's encoded values.
// Part of the camera model; the vision stage locates edges in linear light (linear_photo).
#include <opencv2/core/mat.hpp>

#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace scara::compiler {

//! Encoded value <-> linear light, both on 0..1.
struct ToneCurve {
  enum class Kind {
    kSrgb,    //!< IEC 61966-2-1 (a linear toe, then a 2.4 power; about gamma 2.2): what webcams deliver
    kLinear,  //!< values are linear light already (synthetic or raw photos)
    kGamma,   //!< encoded = linear^(1/gamma)
  };
  Kind kind = Kind::kSrgb;
  double gamma = 2.2;  //!< kGamma only, 1-4

  double to_linear(double encoded) const;
  double to_encoded(double linear) const;
  bool operator==(const ToneCurve&) const = default;
};

//! "srgb", "linear" or "gamma G" (G as shortest text), as the camera file and --tone spell it.
std::string tone_text(const ToneCurve& tone);

//! Parses tone_text's forms; the error names the allowed ones.
Expected<ToneCurve, std::string> parse_tone(std::string_view text);

//! The decoded 8-bit photo (grey, BGR or BGRA) in linear light as 16-bit (0..65535) of the same
//! channels, through the tone curve; a kLinear photo is returned as it is (8-bit, already linear).
//! 16 bits keep the darks that an 8-bit linear copy would merge (sRGB codes 0..12 all become 0..1).
cv::Mat linear_photo(const cv::Mat& decoded, const ToneCurve& tone);

}  // namespace scara::compiler
