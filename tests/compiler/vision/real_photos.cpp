// Real photos and their feature centres (see real_photos.hpp).
#include "real_photos.hpp"

#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <limits>

#include "compiler/calibration/calibration.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "compiler/vision/photo/photo_file.hpp"

namespace scara::testing {
namespace {

compiler::PointPx centroid_px(const std::vector<compiler::PointPx>& ring) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& p = ring[i];
    const auto& q = ring[(i + 1) % ring.size()];
    const double c = p.x_px * q.y_px - q.x_px * p.y_px;
    a += c;
    cx += (p.x_px + q.x_px) * c;
    cy += (p.y_px + q.y_px) * c;
  }
  if (std::abs(a) < 1e-9) return ring.empty() ? compiler::PointPx{} : ring.front();
  return {cx / (3 * a), cy / (3 * a)};
}

}  // namespace

std::vector<RealPhoto> real_photos(const std::string& samples_dir) {
  const YAML::Node root = YAML::LoadFile(samples_dir + "/real-photos/centres.json");
  std::vector<RealPhoto> photos;
  for (const auto& entry : root) {
    RealPhoto photo{entry.first.as<std::string>(), {}};
    for (const auto& c : entry.second["centres_px"]) photo.centres_px.push_back({c[0].as<double>(), c[1].as<double>()});
    photos.push_back(std::move(photo));
  }
  return photos;
}

RealPhotoScore score_real_photo(const std::string& samples_dir, const RealPhoto& photo,
                                const compiler::VisionOptions& options, const compiler::ToneCurve& tone) {
  RealPhotoScore score;
  score.features = static_cast<int>(photo.centres_px.size());
  auto decoded = compiler::load_photo(samples_dir + "/real-photos/" + photo.path);
  if (!decoded) {
    score.failure = decoded.error();
    return score;
  }
  const auto calibration = compiler::load_calibration(samples_dir + "/real-photos/scale-0.7mm.yaml");
  if (!calibration) {
    score.failure = calibration.error();
    return score;
  }
  auto result = compiler::extract_outlines(compiler::linear_photo(*decoded, tone), *calibration, std::nullopt, options);
  if (!result) {
    score.failure = result.error().describe();
    return score;
  }
  score.succeeded = true;
  std::vector<bool> matched(photo.centres_px.size(), false);
  for (const compiler::ShapePx& shape : result->shapes_px) {
    const compiler::PointPx c = centroid_px(shape.outer.points);
    bool near_any = false;
    for (std::size_t i = 0; i < photo.centres_px.size(); ++i)
      if (std::hypot(c.x_px - photo.centres_px[i].x_px, c.y_px - photo.centres_px[i].y_px) <= kMatchPx) {
        matched[i] = true;
        near_any = true;
      }
    score.unmatched_rings += !near_any;
  }
  for (bool m : matched) score.found += m;
  return score;
}

}  // namespace scara::testing
