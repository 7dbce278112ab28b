// WebP through libwebp (still images; an animation is refused).
#include <opencv2/imgproc.hpp>
#include <webp/decode.h>

#include "compiler/vision/photo/photo_file_codecs.hpp"
#include "base/number_text.hpp"

namespace scara::compiler::photo_codecs {

using scara::concat;

Expected<cv::Mat, std::string> decode_webp(std::string_view bytes, bool grey) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  WebPBitstreamFeatures features;
  const VP8StatusCode status = WebPGetFeatures(data, bytes.size(), &features);
  if (status == VP8_STATUS_NOT_ENOUGH_DATA) return Unexpected(std::string("truncated or corrupt image (the WebP header is cut)"));
  if (status != VP8_STATUS_OK) return Unexpected(std::string("truncated or corrupt image (not a readable WebP)"));
  if (features.has_animation) return Unexpected(std::string("an animated WebP, not a photo"));
  if (auto why = size_refusal(features.width, features.height)) return Unexpected(*why);
  cv::Mat image(features.height, features.width, features.has_alpha ? CV_8UC4 : CV_8UC3);
  const auto out_size = static_cast<std::size_t>(image.total() * image.elemSize());
  const auto step = static_cast<int>(image.step);
  const std::uint8_t* decoded = features.has_alpha ? WebPDecodeBGRAInto(data, bytes.size(), image.data, out_size, step)
                                                   : WebPDecodeBGRInto(data, bytes.size(), image.data, out_size, step);
  if (decoded == nullptr) return Unexpected(std::string("truncated or corrupt image (libwebp could not decode it)"));
  if (features.has_alpha) {
    auto opaque = opaque_without_alpha(image);
    if (!opaque) return opaque;
    image = std::move(*opaque);
  }
  if (!grey) return image;
  cv::Mat grey_image;
  cv::cvtColor(image, grey_image, cv::COLOR_BGR2GRAY);
  return grey_image;
}

}  // namespace scara::compiler::photo_codecs
