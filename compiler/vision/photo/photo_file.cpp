#include "compiler/vision/photo/photo_file.hpp"

#include <filesystem>
#include <new>
#include <opencv2/core.hpp>
#include <optional>

#include "compiler/vision/photo/photo_file_codecs.hpp"
#include "formats/atomic_file.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {

using scara::concat;

namespace {

unsigned byte(std::string_view b, std::size_t i) { return static_cast<unsigned char>(b[i]); }
unsigned be16(std::string_view b, std::size_t i) { return byte(b, i) << 8 | byte(b, i + 1); }
std::int64_t be32(std::string_view b, std::size_t i) {
  return static_cast<std::int64_t>(be16(b, i)) << 16 | be16(b, i + 2);
}

//! Whether the JPEG's marker segments (skipping APPn, so an EXIF thumbnail's own markers do not
//! count) and the entropy-coded data after each start of scan reach the end-of-image marker.
bool jpeg_reaches_its_end(std::string_view b) {
  std::size_t i = 2;  // after SOI
  while (i + 2 <= b.size()) {
    if (byte(b, i) != 0xFF) return false;
    const unsigned marker = byte(b, i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD9) return true;
    if (i + 4 > b.size()) return false;
    const std::size_t length = be16(b, i + 2);
    if (length < 2 || i + 2 + length > b.size()) return false;
    i += 2 + length;
    if (marker == 0xDA) {  // entropy-coded data: FF 00 is a stuffed byte, FF D0..D7 a restart
      while (i + 1 < b.size() && !(byte(b, i) == 0xFF && byte(b, i + 1) != 0 && (byte(b, i + 1) < 0xD0 || byte(b, i + 1) > 0xD7)))
        ++i;
    }
  }
  return false;
}

bool starts_with(std::string_view b, std::string_view prefix) { return b.substr(0, prefix.size()) == prefix; }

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

namespace photo_codecs {

std::optional<std::string> size_refusal(std::int64_t width, std::int64_t height) {
  if (width * height <= kMaxPhotoPixels) return std::nullopt;
  return concat(std::to_string(width), "x", std::to_string(height), " px is over the limit of ",
                std::to_string(kMaxPhotoPixels), " pixels");
}

std::optional<std::string> transparency_refusal(std::int64_t transparent, std::int64_t pixels) {
  if (transparent == 0) return std::nullopt;
  return concat("the photo has transparency (", transparent == pixels ? "every one" : std::to_string(transparent), " of its ",
                std::to_string(pixels), " pixels not opaque); a camera photo has none, and what lies under the "
                "transparent pixels is not what the camera saw: flatten the image onto its background first");
}

Expected<cv::Mat, std::string> opaque_without_alpha(const cv::Mat& with_alpha) {
  const int channels = with_alpha.channels();
  std::int64_t transparent = 0;
  for (int y = 0; y < with_alpha.rows; ++y) {
    const uchar* row = with_alpha.ptr(y);
    for (int x = 0; x < with_alpha.cols; ++x) transparent += row[x * channels + channels - 1] != 255;
  }
  if (auto why = transparency_refusal(transparent, static_cast<std::int64_t>(with_alpha.total()))) return Unexpected(*why);
  cv::Mat opaque(with_alpha.size(), CV_8UC(channels - 1));
  const int from_to[] = {0, 0, 1, 1, 2, 2};
  cv::mixChannels(&with_alpha, 1, &opaque, 1, from_to, static_cast<std::size_t>(channels - 1));
  return opaque;
}

cv::Mat grey_from_bgr(const cv::Mat& bgr) {
  constexpr int kB = 1868, kG = 9617, kR = 4899, kShift = 14;  // 0.114, 0.587, 0.299 of 2^14
  cv::Mat grey(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* in = bgr.ptr<cv::Vec3b>(y);
    uchar* out = grey.ptr(y);
    for (int x = 0; x < bgr.cols; ++x)
      out[x] = static_cast<uchar>((in[x][0] * kB + in[x][1] * kG + in[x][2] * kR + (1 << (kShift - 1))) >> kShift);
  }
  return grey;
}

}  // namespace photo_codecs

Expected<cv::Mat, std::string> decode_photo(std::string_view bytes, const std::string& path, bool grey) {
  if (bytes.empty()) return Unexpected(concat(path, ": an empty file, not an image"));
  Expected<cv::Mat, std::string> photo = Unexpected(std::string());
  try {
    if (starts_with(bytes, "\xFF\xD8\xFF")) {
      if (!jpeg_reaches_its_end(bytes))
        return Unexpected(concat(path, ": truncated or corrupt image (the JPEG does not reach its end-of-image marker)"));
      photo = photo_codecs::decode_jpeg(bytes, grey);
    } else if (starts_with(bytes, "\x89PNG\r\n\x1a\n")) {
      photo = photo_codecs::decode_png(bytes, grey);
    } else if (bytes.size() >= 12 && starts_with(bytes, "RIFF") && bytes.substr(8, 4) == "WEBP") {
      photo = photo_codecs::decode_webp(bytes, grey);
    } else if (starts_with(bytes, std::string_view("II*\0", 4)) || starts_with(bytes, std::string_view("MM\0*", 4)) ||
               starts_with(bytes, std::string_view("II+\0", 4)) || starts_with(bytes, std::string_view("MM\0+", 4))) {
      photo = photo_codecs::decode_tiff(bytes, grey);
    } else {
      return Unexpected(concat(path, ": not a readable image (JPEG, PNG, TIFF or WebP)"));
    }
  } catch (const std::bad_alloc&) {
    return Unexpected(concat(path, ": the image is too large to decode in the memory available"));
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem) return Unexpected(concat(path, ": the image is too large to decode in the memory available"));
    throw;
  }
  if (!photo) return Unexpected(concat(path, ": ", photo.error()));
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
