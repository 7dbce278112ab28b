#pragma once
// Reading a photo file into pixels, refusing what would silently lose part of it.
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace scara::compiler {

//! Larger files or images are refused before decoding: no camera comes near them, and a
//! decoded image of this size already takes 600 MB.
inline constexpr std::uintmax_t kMaxPhotoFileBytes = 512u * 1024 * 1024;
inline constexpr std::int64_t kMaxPhotoPixels = 200'000'000;

//! The photo's pixels as they leave the sensor: 8-bit BGR (grey with `grey`), from JPEG, PNG,
//! TIFF or WebP. The EXIF orientation tag is ignored on purpose: the calibration maps the
//! sensor's pixels, so a photo rotated for display would be mapped wrongly. Refused: a JPEG
//! that does not reach its end-of-image marker or on which libjpeg warns of damaged data (it
//! would make up the rows it cannot decode), any damage the other libraries report, and an
//! image with any pixel not fully opaque (what lies under it is not what the camera saw).
Expected<cv::Mat, std::string> load_photo(const std::string& path, bool grey = false);

//! The EXIF Orientation tag of a JPEG (1..8; 1 is upright), or nothing when it has none.
std::optional<int> exif_orientation(std::string_view jpeg_bytes);

//! The file's bytes, refused when missing, a folder, unreadable or over kMaxPhotoFileBytes.
Expected<std::string, std::string> read_photo_bytes(const std::string& path);

//! The same for bytes already read (`path` names them in messages).
Expected<cv::Mat, std::string> decode_photo(std::string_view bytes, const std::string& path, bool grey = false);

//! An 8-bit grey or BGR image as PNG bytes (fast compression; for previews).
std::string encode_png(const cv::Mat& image);

}  // namespace scara::compiler
