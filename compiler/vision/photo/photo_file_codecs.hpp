#pragma once
// The decoders behind photo_file.hpp, one per format. Each returns 8-bit BGR (grey with
// `grey`) or the reason, without the file's name, why the bytes are not a whole opaque photo.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace scara::compiler::photo_codecs {

Expected<cv::Mat, std::string> decode_jpeg(std::string_view bytes, bool grey);
Expected<cv::Mat, std::string> decode_png(std::string_view bytes, bool grey);
Expected<cv::Mat, std::string> decode_webp(std::string_view bytes, bool grey);
Expected<cv::Mat, std::string> decode_tiff(std::string_view bytes, bool grey);

//! Why an image of this size is refused (over kMaxPhotoPixels), or nothing.
std::optional<std::string> size_refusal(std::int64_t width, std::int64_t height);

//! Why an image with `transparent` of `pixels` pixels not fully opaque is refused, or nothing.
std::optional<std::string> transparency_refusal(std::int64_t transparent, std::int64_t pixels);

//! BGRA (or grey+alpha) pixels without their alpha: refused when any pixel is not opaque.
Expected<cv::Mat, std::string> opaque_without_alpha(const cv::Mat& with_alpha);

//! Grey from BGR with Rec. 601's weights in 14-bit fixed point, rounded (OpenCV's codecs'
//! conversion for TIFF and CMYK JPEG, which cv::cvtColor's differs from by 1 at times).
cv::Mat grey_from_bgr(const cv::Mat& bgr);

}  // namespace scara::compiler::photo_codecs
