// PNG through libpng, both ways: the photo reader's decoder and the previews' encoder.
#include <algorithm>
#include <csetjmp>
#include <png.h>
#include <new>
#include <stdexcept>
#include <vector>

#include "compiler/vision/photo/photo_file.hpp"
#include "compiler/vision/photo/photo_file_codecs.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {

using scara::concat;

namespace {

struct PngInput {
  std::string_view bytes;
  std::size_t at = 0;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto& in = *static_cast<PngInput*>(png_get_io_ptr(png));
  if (count > in.bytes.size() - in.at) png_error(png, "the file ends before the image does");
  std::copy_n(in.bytes.data() + in.at, count, out);
  in.at += count;
}

struct PngErrors {
  std::string message;
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp text) {
  static_cast<PngErrors*>(png_get_error_ptr(png))->message = text;
  png_longjmp(png, 1);
}

//! libpng's warnings (an unknown or damaged ancillary chunk, an sRGB profile it dislikes)
//! leave the pixels whole.
void on_png_warning(png_structp, png_const_charp) {}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

//! Runs libpng; what it touches after setjmp lives in the arguments.
bool run_libpng_read(ReadStructs& s, PngInput& in, bool grey, cv::Mat& image, std::optional<std::string>& oversized) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_read_fn(s.png, &in, read_from_memory);
  png_read_info(s.png, s.info);
  const png_uint_32 width = png_get_image_width(s.png, s.info), height = png_get_image_height(s.png, s.info);
  oversized = photo_codecs::size_refusal(width, height);
  if (oversized) return false;
  const int colour_type = png_get_color_type(s.png, s.info);
  const int bit_depth = png_get_bit_depth(s.png, s.info);
  const bool alpha = (colour_type & PNG_COLOR_MASK_ALPHA) || png_get_valid(s.png, s.info, PNG_INFO_tRNS);
  if (bit_depth == 16) png_set_strip_16(s.png);
  if (alpha) png_set_tRNS_to_alpha(s.png);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (!(colour_type & PNG_COLOR_MASK_COLOR) && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if ((colour_type & PNG_COLOR_MASK_COLOR) && !grey) png_set_bgr(s.png);
  else if (!grey) png_set_gray_to_rgb(s.png);
  else png_set_rgb_to_gray(s.png, PNG_ERROR_ACTION_NONE, 0.299, 0.587);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  image.create(static_cast<int>(height), static_cast<int>(width), CV_8UC(png_get_channels(s.png, s.info)));
  std::vector<png_bytep> rows(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = image.ptr(static_cast<int>(y));
  png_read_image(s.png, rows.data());
  png_read_end(s.png, nullptr);
  return true;
}

struct PngOutput {
  std::string bytes;
};

void write_to_memory(png_structp png, png_bytep data, png_size_t count) {
  static_cast<PngOutput*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), count);
}

void flush_nothing(png_structp) {}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

bool run_libpng_write(WriteStructs& s, const cv::Mat& image, PngOutput& out) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_write_fn(s.png, &out, write_to_memory, flush_nothing);
  // Fast settings (the previews are large and written once): the Sub filter, zlib's fastest
  // level and run-length matching, which suit flat drawing colours.
  png_set_filter(s.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(s.png, 1);
  png_set_compression_strategy(s.png, 3);  // Z_RLE
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), 8,
               image.channels() == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(s.png, s.info);
  png_set_bgr(s.png);
  for (int y = 0; y < image.rows; ++y) png_write_row(s.png, image.ptr(y));
  png_write_end(s.png, s.info);
  return true;
}

}  // namespace

namespace photo_codecs {

Expected<cv::Mat, std::string> decode_png(std::string_view bytes, bool grey) {
  // The size from the header chunk first: libpng reads every chunk up to the image data first.
  if (bytes.size() >= 24 && bytes.substr(12, 4) == "IHDR") {
    const auto be32 = [&](std::size_t at) {
      std::int64_t v = 0;
      for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
      return v;
    };
    if (auto why = size_refusal(be32(16), be32(20))) return Unexpected(*why);
  }
  PngErrors errors;
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, on_png_error, on_png_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
  PngInput in{bytes};
  cv::Mat image;
  std::optional<std::string> oversized;
  if (!run_libpng_read(s, in, grey, image, oversized)) {
    if (oversized) return Unexpected(*oversized);
    return Unexpected(concat("truncated or corrupt image (libpng: ", errors.message, ")"));
  }
  if (image.channels() == 2 || image.channels() == 4) return opaque_without_alpha(image);
  return image;
}

}  // namespace photo_codecs

std::string encode_png(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("encode_png: a non-empty 8-bit grey or BGR image only");
  PngErrors errors;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, on_png_error, on_png_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
  PngOutput out;
  // With the image checked above and a sink in memory, libpng fails only for want of memory.
  if (!run_libpng_write(s, image, out)) throw std::bad_alloc();
  return std::move(out.bytes);
}

}  // namespace scara::compiler
