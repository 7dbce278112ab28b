#include "compiler/vision/photo_file.hpp"

#include <filesystem>
#include <new>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "formats/atomic_file.hpp"
#include "formats/number_text.hpp"

namespace scara::compiler {

using formats::concat;

namespace {

struct Size {
  std::int64_t width = 0, height = 0;
};

unsigned byte(std::string_view b, std::size_t i) { return static_cast<unsigned char>(b[i]); }
unsigned be16(std::string_view b, std::size_t i) { return byte(b, i) << 8 | byte(b, i + 1); }
std::int64_t be32(std::string_view b, std::size_t i) {
  return static_cast<std::int64_t>(be16(b, i)) << 16 | be16(b, i + 2);
}

struct JpegScan {
  std::optional<Size> size;
  bool complete = false;  // the end-of-image marker follows the entropy-coded data
};

//! Walks the JPEG's marker segments (skipping APPn, so an EXIF thumbnail's own markers do not
//! count) and the entropy-coded data after each start of scan, up to the end-of-image marker.
JpegScan scan_jpeg(std::string_view b) {
  JpegScan scan;
  std::size_t i = 2;  // after SOI
  while (i + 2 <= b.size()) {
    if (byte(b, i) != 0xFF) return scan;
    const unsigned marker = byte(b, i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD9) {
      scan.complete = true;
      return scan;
    }
    if (i + 4 > b.size()) return scan;
    const std::size_t length = be16(b, i + 2);
    if (length < 2 || i + 2 + length > b.size()) return scan;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof && length >= 7 && !scan.size) scan.size = Size{be16(b, i + 7), be16(b, i + 5)};
    i += 2 + length;
    if (marker == 0xDA) {  // entropy-coded data: FF 00 is a stuffed byte, FF D0..D7 a restart
      while (i + 1 < b.size() && !(byte(b, i) == 0xFF && byte(b, i + 1) != 0 && (byte(b, i + 1) < 0xD0 || byte(b, i + 1) > 0xD7)))
        ++i;
    }
  }
  return scan;
}

}  // namespace

std::optional<int> exif_orientation(std::string_view b) {
  if (b.size() < 4 || byte(b, 0) != 0xFF || byte(b, 1) != 0xD8) return std::nullopt;
  std::size_t i = 2;
  while (i + 4 <= b.size() && byte(b, i) == 0xFF && byte(b, i + 1) != 0xDA) {
    const std::size_t length = be16(b, i + 2);
    if (length < 2 || i + 2 + length > b.size()) return std::nullopt;
    const std::string_view segment = b.substr(i + 4, length - 2);
    if (byte(b, i + 1) == 0xE1 && segment.size() >= 14 && segment.substr(0, 6) == std::string_view("Exif\0\0", 6)) {
      const std::string_view tiff = segment.substr(6);
      const bool little = tiff.substr(0, 2) == "II";
      if (!little && tiff.substr(0, 2) != "MM") return std::nullopt;
      const auto u16 = [&](std::size_t at) { return little ? byte(tiff, at) | byte(tiff, at + 1) << 8 : be16(tiff, at); };
      const auto u32 = [&](std::size_t at) -> std::size_t {
        return little ? static_cast<std::size_t>(u16(at)) | static_cast<std::size_t>(u16(at + 2)) << 16
                      : static_cast<std::size_t>(be32(tiff, at));
      };
      const std::size_t ifd = u32(4);
      if (ifd + 2 > tiff.size()) return std::nullopt;
      const unsigned entries = u16(ifd);
      for (unsigned e = 0; e < entries && ifd + 2 + 12 * (e + 1) <= tiff.size(); ++e) {
        const std::size_t entry = ifd + 2 + 12 * e;
        if (u16(entry) == 0x0112) return static_cast<int>(u16(entry + 8));
      }
      return std::nullopt;
    }
    i += 2 + length;
  }
  return std::nullopt;
}

Expected<cv::Mat, std::string> decode_photo(std::string_view bytes, const std::string& path, bool grey) {
  if (bytes.empty()) return Unexpected(concat(path, ": an empty file, not an image"));
  std::optional<Size> size;
  const bool jpeg = bytes.size() >= 4 && byte(bytes, 0) == 0xFF && byte(bytes, 1) == 0xD8;
  if (jpeg) {
    const auto scan = scan_jpeg(bytes);
    if (!scan.complete) return Unexpected(concat(path, ": truncated or corrupt image (the JPEG does not reach its end-of-image marker)"));
    size = scan.size;
  } else if (bytes.size() >= 24 && bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n" && bytes.substr(12, 4) == "IHDR") {
    size = Size{be32(bytes, 16), be32(bytes, 20)};
  }
  if (size && size->width * size->height > kMaxPhotoPixels)
    return Unexpected(concat(path, ": ", std::to_string(size->width), "x", std::to_string(size->height),
                             " px is over the limit of ", std::to_string(kMaxPhotoPixels), " pixels"));
  const int flags = (grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR) | cv::IMREAD_IGNORE_ORIENTATION;
  cv::Mat photo;
  try {
    const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    photo = cv::imdecode(encoded, flags);
  } catch (const cv::Exception& e) {
    return Unexpected(concat(path, ": not a readable image (", e.err, ")"));
  } catch (const std::bad_alloc&) {
    return Unexpected(concat(path, ": the image is too large to decode in the memory available"));
  }
  if (photo.empty()) return Unexpected(concat(path, ": not a readable image (JPEG, PNG, ...), or a truncated or corrupt one"));
  return photo;
}

Expected<std::string, std::string> read_photo_bytes(const std::string& path) {
  if (auto why = formats::unreadable_reason(path)) return Unexpected(concat(path, ": cannot read the photo: ", *why));
  std::error_code ec;
  const auto too_large = concat(path, ": larger than ", std::to_string(kMaxPhotoFileBytes >> 20), " MiB, not a photo");
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) > kMaxPhotoFileBytes)
    return Unexpected(too_large);
  auto bytes = formats::read_file(path, kMaxPhotoFileBytes);
  if (!bytes) return Unexpected(concat(path, ": cannot read the photo"));
  if (bytes->size() > kMaxPhotoFileBytes) return Unexpected(too_large);
  return std::move(*bytes);
}

Expected<cv::Mat, std::string> load_photo(const std::string& path, bool grey) {
  const auto bytes = read_photo_bytes(path);
  if (!bytes) return Unexpected(bytes.error());
  return decode_photo(*bytes, path, grey);
}

}  // namespace scara::compiler
