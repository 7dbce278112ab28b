// TIFF through libtiff (the first image of the file), read as RGBA whatever its layout.
#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <tiffio.h>
#include <vector>

#include "compiler/vision/photo/photo_file_codecs.hpp"
#include "base/number_text.hpp"

namespace scara::compiler::photo_codecs {

using scara::concat;

namespace {

struct TiffInput {
  std::string_view bytes;
  toff_t at = 0;
  std::string error = {};  // libtiff's first error
};

TiffInput& input(thandle_t h) { return *static_cast<TiffInput*>(h); }

tmsize_t read_proc(thandle_t h, void* out, tmsize_t count) {
  TiffInput& in = input(h);
  if (count < 0 || in.at >= in.bytes.size()) return 0;
  const auto n = std::min<toff_t>(static_cast<toff_t>(count), in.bytes.size() - in.at);
  std::copy_n(in.bytes.data() + in.at, n, static_cast<char*>(out));
  in.at += n;
  return static_cast<tmsize_t>(n);
}

tmsize_t write_proc(thandle_t, void*, tmsize_t) { return 0; }

toff_t seek_proc(thandle_t h, toff_t offset, int whence) {
  TiffInput& in = input(h);
  const toff_t base = whence == SEEK_CUR ? in.at : whence == SEEK_END ? in.bytes.size() : 0;
  in.at = base + offset;
  return in.at;
}

int close_proc(thandle_t) { return 0; }
toff_t size_proc(thandle_t h) { return input(h).bytes.size(); }
int map_proc(thandle_t, void**, toff_t*) { return 0; }
void unmap_proc(thandle_t, void*, toff_t) {}

int on_error(TIFF*, void* user, const char* module, const char* format, va_list args) {
  auto& in = *static_cast<TiffInput*>(user);
  if (in.error.empty()) {
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    in.error = module ? concat(module, ": ", text) : std::string(text);
  }
  return 1;
}

//! libtiff's warnings (unknown tags, odd but readable fields) leave the pixels whole.
int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

}  // namespace

Expected<cv::Mat, std::string> decode_tiff(std::string_view bytes, bool grey) {
  TiffInput in{bytes};
  const std::unique_ptr<TIFFOpenOptions, void (*)(TIFFOpenOptions*)> options(TIFFOpenOptionsAlloc(), TIFFOpenOptionsFree);
  TIFFOpenOptionsSetErrorHandlerExtR(options.get(), on_error, &in);
  TIFFOpenOptionsSetWarningHandlerExtR(options.get(), on_warning, &in);
  const std::unique_ptr<TIFF, void (*)(TIFF*)> tiff(
      TIFFClientOpenExt("photo", "rm", &in, read_proc, write_proc, seek_proc, close_proc, size_proc, map_proc,
                        unmap_proc, options.get()),
      TIFFClose);
  const auto refused = [&] { return Unexpected(concat("truncated or corrupt image (libtiff: ", in.error.empty() ? "no image" : in.error, ")")); };
  if (!tiff) return refused();
  std::uint32_t width = 0, height = 0;
  TIFFGetField(tiff.get(), TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tiff.get(), TIFFTAG_IMAGELENGTH, &height);
  if (auto why = size_refusal(width, height)) return Unexpected(*why);
  if (width == 0 || height == 0) return refused();
  // ABGR words, top row first; a damaged strip fails the read (stop on error).
  std::vector<std::uint32_t> raster(static_cast<std::size_t>(width) * height);
  if (!TIFFReadRGBAImageOriented(tiff.get(), width, height, raster.data(), ORIENTATION_TOPLEFT, 1) || !in.error.empty())
    return refused();
  cv::Mat bgra(static_cast<int>(height), static_cast<int>(width), CV_8UC4);
  for (int y = 0; y < bgra.rows; ++y) {
    const std::uint32_t* in_row = raster.data() + static_cast<std::size_t>(y) * width;
    auto* out = bgra.ptr<cv::Vec4b>(y);
    for (int x = 0; x < bgra.cols; ++x)
      out[x] = cv::Vec4b(static_cast<uchar>(TIFFGetB(in_row[x])), static_cast<uchar>(TIFFGetG(in_row[x])),
                         static_cast<uchar>(TIFFGetR(in_row[x])), static_cast<uchar>(TIFFGetA(in_row[x])));
  }
  auto image = opaque_without_alpha(bgra);
  if (!image || !grey) return image;
  return grey_from_bgr(*image);
}

}  // namespace scara::compiler::photo_codecs
