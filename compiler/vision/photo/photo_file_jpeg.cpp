// JPEG through libjpeg-turbo: its warnings (corrupt data, a premature end, an inconsistent
// progression) refuse the photo, where a viewer would show the rows it could not decode as grey.
#include <csetjmp>
#include <cstdio>
#include <jpeglib.h>
#include <jerror.h>

#include "compiler/vision/photo/photo_file_codecs.hpp"
#include "base/number_text.hpp"

namespace scara::compiler::photo_codecs {

using scara::concat;

namespace {

//! More scans than any encoder writes (libjpeg-turbo's own tools suggest 500); a file with
//! more is hostile, and each scan costs a pass over the whole image.
constexpr int kMaxScans = 1000;

struct Decoder {
  jpeg_decompress_struct info{};
  jpeg_error_mgr errors{};
  jpeg_progress_mgr progress{};
  std::jmp_buf failed{};
  std::string error;         // libjpeg's message when it gave up
  std::string first_damage;  // its first warning that the data is damaged
  int damage_warnings = 0;
  bool too_many_scans = false;
  std::optional<std::string> oversized;
};

Decoder& decoder_of(j_common_ptr info) { return *static_cast<Decoder*>(info->client_data); }

std::string message_of(j_common_ptr info) {
  char text[JMSG_LENGTH_MAX] = {};
  (*info->err->format_message)(info, text);
  return text;
}

[[noreturn]] void on_error(j_common_ptr info) {
  Decoder& d = decoder_of(info);
  d.error = message_of(info);
  std::longjmp(d.failed, 1);
}

//! Warnings (level -1) about the pixels are counted; an unknown JFIF revision, Adobe transform
//! code or a bad ICC marker leave the pixels whole. Trace messages (level >= 0) are dropped.
void on_message(j_common_ptr info, int level) {
  if (level >= 0) return;
  const int code = info->err->msg_code;
  if (code == JWRN_JFIF_MAJOR || code == JWRN_ADOBE_XFORM || code == JWRN_BOGUS_ICC) return;
  Decoder& d = decoder_of(info);
  if (d.damage_warnings++ == 0) d.first_damage = message_of(info);
}

void on_progress(j_common_ptr info) {
  auto* dinfo = reinterpret_cast<j_decompress_ptr>(info);
  if (dinfo->input_scan_number > kMaxScans) {
    decoder_of(info).too_many_scans = true;
    std::longjmp(decoder_of(info).failed, 1);
  }
}

//! Adobe's inverted CMYK (what libjpeg returns for 4-component files) as BGR.
cv::Mat bgr_from_inverted_cmyk(const cv::Mat& cmyk) {
  cv::Mat bgr(cmyk.size(), CV_8UC3);
  for (int y = 0; y < cmyk.rows; ++y) {
    const auto* in = cmyk.ptr<cv::Vec4b>(y);
    auto* out = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < cmyk.cols; ++x) {
      const int k = in[x][3];
      for (int c = 0; c < 3; ++c) out[x][2 - c] = static_cast<unsigned char>((in[x][c] * k + 127) / 255);
    }
  }
  return bgr;
}

//! Runs libjpeg on `d`; every object it touches after setjmp lives in `d` or `image`.
bool run_libjpeg(Decoder& d, std::string_view bytes, bool grey, cv::Mat& image, bool& cmyk) {
  if (setjmp(d.failed)) {
    jpeg_destroy_decompress(&d.info);
    return false;
  }
  jpeg_create_decompress(&d.info);
  jpeg_mem_src(&d.info, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  d.info.progress = &d.progress;
  jpeg_read_header(&d.info, TRUE);
  d.oversized = size_refusal(d.info.image_width, d.info.image_height);
  if (d.oversized) {
    jpeg_destroy_decompress(&d.info);
    return false;
  }
  cmyk = d.info.num_components == 4;
  d.info.out_color_space = cmyk ? JCS_CMYK : grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&d.info);
  try {
    image.create(static_cast<int>(d.info.output_height), static_cast<int>(d.info.output_width),
                 CV_8UC(d.info.output_components));
  } catch (...) {
    jpeg_destroy_decompress(&d.info);
    throw;
  }
  while (d.info.output_scanline < d.info.output_height) {
    JSAMPROW row = image.ptr(static_cast<int>(d.info.output_scanline));
    jpeg_read_scanlines(&d.info, &row, 1);
  }
  jpeg_finish_decompress(&d.info);
  jpeg_destroy_decompress(&d.info);
  return true;
}

}  // namespace

Expected<cv::Mat, std::string> decode_jpeg(std::string_view bytes, bool grey) {
  Decoder d;
  d.info.err = jpeg_std_error(&d.errors);
  d.errors.error_exit = on_error;
  d.errors.emit_message = on_message;
  d.info.client_data = &d;
  d.progress.progress_monitor = on_progress;
  cv::Mat image;
  bool cmyk = false;
  const bool decoded = run_libjpeg(d, bytes, grey, image, cmyk);
  if (d.oversized) return Unexpected(*d.oversized);
  if (d.too_many_scans) return Unexpected(concat("a JPEG of over ", std::to_string(kMaxScans), " scans, not a photo"));
  if (!decoded) return Unexpected(concat("not a readable JPEG (libjpeg: ", d.error, ")"));
  if (d.damage_warnings > 0)
    return Unexpected(concat("truncated or corrupt image (libjpeg: \"", d.first_damage, "\"",
                             d.damage_warnings > 1 ? concat(", and ", std::to_string(d.damage_warnings - 1), " more warnings") : "",
                             "; part of the photo would be made up)"));
  if (!cmyk) return image;
  cv::Mat bgr = bgr_from_inverted_cmyk(image);
  return grey ? grey_from_bgr(bgr) : bgr;
}

}  // namespace scara::compiler::photo_codecs
