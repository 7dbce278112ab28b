// The photo reader: the same pixels as OpenCV's codecs for whole photos, and a refusal naming
// the damage for damaged JPEGs (mid-file, progressive, cut), transparent images and cut files.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "compiler/vision/photo/photo_file.hpp"
#include "formats/atomic_file.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

std::string sample(const std::string& name) { return *formats::read_file(kSamples + "/photos/" + name); }

std::string encoded(const std::string& ext, const cv::Mat& image, const std::vector<int>& params = {}) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes, params)) << ext;
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat opencv_decoded(const std::string& bytes, bool grey) {
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  return cv::imdecode(buffer, (grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR) | cv::IMREAD_IGNORE_ORIENTATION);
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::string refusal(const std::string& bytes, bool grey = false) {
  const auto photo = decode_photo(bytes, "p", grey);
  return photo ? std::string("(decoded)") : photo.error();
}

// A photo-like test image: smooth gradients and a few edges, so JPEG damage shows.
cv::Mat test_image(int width, int height, std::uint32_t seed) {
  cv::Mat image(height, width, CV_8UC3);
  std::mt19937 rng(seed);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 255 / width), static_cast<uchar>(y * 255 / height),
                                            static_cast<uchar>((x / 40 + y / 40) % 2 ? 200 : 40));
  cv::Mat noise(height, width, CV_8UC3);
  cv::randu(noise, 0, 24);
  return image + noise;
}

// Where the entropy-coded data of the first scan starts and the end-of-image marker is.
std::pair<std::size_t, std::size_t> entropy_span(const std::string& jpeg) {
  const std::size_t sos = jpeg.find("\xFF\xDA");
  const std::size_t length = static_cast<unsigned char>(jpeg[sos + 2]) << 8 | static_cast<unsigned char>(jpeg[sos + 3]);
  return {sos + 2 + length, jpeg.rfind("\xFF\xD9")};
}

// `count` bytes from the seed's generator written at `fraction` of the entropy-coded data,
// none 0xFF (so no marker appears and the end-of-image marker stays the file's end).
std::string damaged_mid_file(std::string jpeg, double fraction, std::size_t count, std::uint32_t seed) {
  const auto [begin, end] = entropy_span(jpeg);
  std::mt19937 rng(seed);
  const auto at = begin + static_cast<std::size_t>(fraction * static_cast<double>(end - begin));
  for (std::size_t k = 0; k < count && at + k < end; ++k) jpeg[at + k] = static_cast<char>(rng() % 255);
  return jpeg;
}

TEST(PhotoFile, DecodesTheSamplePhotosToOpenCvsPixels) {
  for (const char* name : {"part-with-hole.jpg", "several-objects.jpg", "pca_test1.jpg", "stuff.jpg", "line-art.jpg", "smarties.png"})
    for (bool grey : {false, true}) {
      const std::string bytes = sample(name);
      const auto photo = decode_photo(bytes, name, grey);
      ASSERT_TRUE(photo) << photo.error();
      EXPECT_TRUE(same_pixels(*photo, opencv_decoded(bytes, grey))) << name << (grey ? " grey" : " colour");
    }
}

TEST(PhotoFile, DecodesEveryFormatAndLayoutToOpenCvsPixels) {
  const cv::Mat colour = test_image(333, 211, 1);
  cv::Mat grey_image;
  cv::extractChannel(colour, grey_image, 1);
  const std::vector<std::pair<std::string, std::string>> files{
      {"baseline JPEG", encoded(".jpg", colour, {cv::IMWRITE_JPEG_QUALITY, 90})},
      {"progressive JPEG", encoded(".jpg", colour, {cv::IMWRITE_JPEG_PROGRESSIVE, 1})},
      {"grey JPEG", encoded(".jpg", grey_image)},
      {"JPEG with restart markers", encoded(".jpg", colour, {cv::IMWRITE_JPEG_RST_INTERVAL, 4})},
      {"PNG", encoded(".png", colour)},
      {"grey PNG", encoded(".png", grey_image)},
      {"16-bit PNG", encoded(".png", [&] { cv::Mat wide; colour.convertTo(wide, CV_16U, 257); return wide; }())},
      {"TIFF", encoded(".tiff", colour)},
      {"lossless WebP", encoded(".webp", colour, {cv::IMWRITE_WEBP_QUALITY, 101})},
      {"WebP", encoded(".webp", colour, {cv::IMWRITE_WEBP_QUALITY, 80})}};
  for (const auto& [what, bytes] : files)
    for (bool grey : {false, true}) {
      const auto photo = decode_photo(bytes, what, grey);
      ASSERT_TRUE(photo) << what << ": " << photo.error();
      EXPECT_TRUE(same_pixels(*photo, opencv_decoded(bytes, grey))) << what << (grey ? " read grey" : "");
    }
}

TEST(PhotoFile, AJpegDamagedMidFileWithItsEndMarkerIsRefused) {
  const std::string jpeg = encoded(".jpg", test_image(640, 480, 2), {cv::IMWRITE_JPEG_QUALITY, 92});
  ASSERT_TRUE(decode_photo(jpeg, "p"));
  // A JPEG has no checksum: damage that still decodes as valid codes passes unseen (as with
  // seed 8 at 0.7 here); what libjpeg notices is refused.
  for (std::uint32_t seed = 1; seed <= 7; ++seed) {
    const std::string damaged = damaged_mid_file(jpeg, 0.3 + 0.05 * seed, 48, seed);
    ASSERT_NE(damaged, jpeg);
    ASSERT_TRUE(damaged.ends_with("\xFF\xD9"));
    const std::string why = refusal(damaged);
    EXPECT_NE(why.find("corrupt"), std::string::npos) << "seed " << seed << ": " << why;
    EXPECT_NE(why.find("libjpeg: \""), std::string::npos) << "names libjpeg's warning: " << why;
  }
}

TEST(PhotoFile, ADamagedProgressiveJpegIsRefused) {
  const std::string jpeg = encoded(".jpg", test_image(640, 480, 3), {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
  ASSERT_TRUE(decode_photo(jpeg, "p"));
  // Across the whole file (20..80 %): the later scans refine what the first one drew. Damage in
  // the last tenth (90 %, seed 8) decodes as valid codes and passes unseen: a JPEG has no checksum.
  for (std::uint32_t seed = 1; seed <= 7; ++seed) {
    const std::size_t at = jpeg.size() * (10 + 10 * seed) / 100;
    std::string damaged = jpeg;
    std::mt19937 rng(seed);
    for (std::size_t k = 0; k < 48; ++k) damaged[at + k] = static_cast<char>(rng() & 0xFF);
    ASSERT_TRUE(damaged.ends_with("\xFF\xD9"));
    const std::string why = refusal(damaged);
    EXPECT_TRUE(why.find("corrupt") != std::string::npos || why.find("not a readable JPEG") != std::string::npos)
        << "seed " << seed << ": " << why;
  }
}

TEST(PhotoFile, ACutJpegIsRefusedEvenWithAnEndMarkerAppended) {
  for (const std::vector<int>& params : {std::vector<int>{}, std::vector<int>{cv::IMWRITE_JPEG_PROGRESSIVE, 1}}) {
    const std::string jpeg = encoded(".jpg", test_image(400, 300, 4), params);
    for (int percent : {20, 50, 90, 99}) {
      const std::string cut = jpeg.substr(0, jpeg.size() * static_cast<std::size_t>(percent) / 100);
      EXPECT_NE(refusal(cut).find("end-of-image marker"), std::string::npos) << percent << " %";
      const std::string why = refusal(cut + "\xFF\xD9");
      EXPECT_NE(why.find("truncated or corrupt image (libjpeg: \""), std::string::npos) << percent << " %: " << why;
    }
  }
}

TEST(PhotoFile, AnImageWithAnyPixelNotOpaqueIsRefused) {
  cv::Mat bgra;
  cv::cvtColor(test_image(64, 48, 5), bgra, cv::COLOR_BGR2BGRA);
  bgra.setTo(cv::Scalar(0, 0, 0, 0));
  const std::string none_opaque = refusal(encoded(".png", bgra));
  EXPECT_NE(none_opaque.find("transparency (every one of its 3072 pixels"), std::string::npos) << none_opaque;
  cv::cvtColor(test_image(64, 48, 5), bgra, cv::COLOR_BGR2BGRA);
  bgra.at<cv::Vec4b>(10, 20)[3] = 254;
  for (const std::string ext : {".png", ".tiff", ".webp"}) {
    const std::vector<int> lossless = ext == ".webp" ? std::vector<int>{cv::IMWRITE_WEBP_QUALITY, 101} : std::vector<int>{};
    const std::string why = refusal(encoded(ext, bgra, lossless), true);
    EXPECT_NE(why.find("transparency (1 of its 3072 pixels not opaque)"), std::string::npos) << ext << ": " << why;
  }
  bgra.at<cv::Vec4b>(10, 20)[3] = 255;
  const auto opaque = decode_photo(encoded(".png", bgra), "p");
  ASSERT_TRUE(opaque) << "an alpha channel that is opaque everywhere hides nothing: " << opaque.error();
  cv::Mat bgr;
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  EXPECT_TRUE(same_pixels(*opaque, bgr));
}

TEST(PhotoFile, CutOrDamagedPngTiffAndWebpAreRefused) {
  const cv::Mat image = test_image(200, 150, 6);
  for (const auto& [ext, params] : std::vector<std::pair<std::string, std::vector<int>>>{
           {".png", {}}, {".tiff", {}}, {".webp", {cv::IMWRITE_WEBP_QUALITY, 101}}, {".webp", {cv::IMWRITE_WEBP_QUALITY, 80}}}) {
    const std::string bytes = encoded(ext, image, params);
    for (int percent : {5, 50, 95}) {
      const std::string why = refusal(bytes.substr(0, bytes.size() * static_cast<std::size_t>(percent) / 100));
      EXPECT_NE(why.find("truncated or corrupt image"), std::string::npos) << ext << " cut at " << percent << " %: " << why;
    }
  }
  std::string png = encoded(".png", image);
  png[png.find("IDAT") + 100] ^= 0x55;  // the chunk's checksum no longer matches
  EXPECT_NE(refusal(png).find("truncated or corrupt image (libpng:"), std::string::npos) << refusal(png);
}

TEST(PhotoFile, OtherFilesAreRefusedNamingTheFormatsRead) {
  EXPECT_NE(refusal("").find("an empty file"), std::string::npos);
  EXPECT_NE(refusal("BM not a bitmap we read").find("not a readable image (JPEG, PNG, TIFF or WebP)"), std::string::npos);
}

TEST(PhotoFile, EncodedPngReadsBackToTheSamePixels) {
  const cv::Mat colour = test_image(123, 77, 7);
  cv::Mat grey_image;
  cv::extractChannel(colour, grey_image, 0);
  for (const cv::Mat& image : {colour, grey_image}) {
    const std::string png = encode_png(image);
    ASSERT_TRUE(png.starts_with("\x89PNG\r\n\x1a\n"));
    const auto back = decode_photo(png, "p", image.channels() == 1);
    ASSERT_TRUE(back) << back.error();
    EXPECT_TRUE(same_pixels(*back, image));
  }
}

}  // namespace
}  // namespace scara::compiler
