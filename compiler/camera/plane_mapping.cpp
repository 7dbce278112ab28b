// The plane mapping px <-> mm, its checks against a photo, its canonical text and fingerprint.
#include "compiler/camera/plane_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "base/number_text.hpp"
#include "base/sha256.hpp"

namespace scara::compiler {

using scara::format_shortest;

const char* to_string(PlaneModel model) {
  switch (model) {
    case PlaneModel::kPaper: return "paper";
    case PlaneModel::kAffine: return "affine";
    case PlaneModel::kHomography: return "homography";
  }
  return "?";
}

std::optional<PlaneModel> plane_model_from_string(const std::string& text) {
  if (text == "paper") return PlaneModel::kPaper;
  if (text == "affine") return PlaneModel::kAffine;
  if (text == "homography") return PlaneModel::kHomography;
  return std::nullopt;
}

geometry::PointMm px_to_mm(const Calibration& c, PointPx p) {
  const auto& h = c.px_to_mm;
  const double x = h[0] * p.x_px + h[1] * p.y_px + h[2];
  const double y = h[3] * p.x_px + h[4] * p.y_px + h[5];
  const double w = h[6] * p.x_px + h[7] * p.y_px + h[8];
  return {x / w, y / w};
}

geometry::RingMm px_to_mm(const Calibration& c, const RingPx& ring) {
  geometry::RingMm out;
  out.points.reserve(ring.points.size());
  for (const PointPx& p : ring.points) out.points.push_back(px_to_mm(c, p));
  return out;
}

std::optional<geometry::RingMm> px_to_mm_in_reach(const Calibration& c, const std::vector<PointPx>& points) {
  geometry::RingMm ring;
  ring.points.reserve(points.size());
  for (const PointPx& p : points) {
    if (!maps_forward(c, p)) return std::nullopt;
    ring.points.push_back(px_to_mm(c, p));
    if (!(std::abs(ring.points.back().x_mm) <= kMaxAbsMm && std::abs(ring.points.back().y_mm) <= kMaxAbsMm))
      return std::nullopt;
  }
  return ring;
}

bool is_singular(const std::array<double, 9>& h) {
  const double det = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) + h[2] * (h[3] * h[7] - h[4] * h[6]);
  return !(std::abs(det) > 1e-12);
}

bool maps_forward(const Calibration& c, PointPx p) {
  const auto& h = c.px_to_mm;
  return h[6] * p.x_px + h[7] * p.y_px + h[8] > 0;
}

std::optional<std::string> mapping_problem(const Calibration& c, int width_px, int height_px) {
  constexpr int kSteps = 8;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; j <= kSteps; ++j) {
      const PointPx p{static_cast<double>(width_px) * i / kSteps, static_cast<double>(height_px) * j / kSteps};
      if (!maps_forward(c, p)) continue;
      const auto mm = px_to_mm(c, p);
      if (!(std::abs(mm.x_mm) <= kMaxAbsMm && std::abs(mm.y_mm) <= kMaxAbsMm))
        return "the calibration maps pixel (" + format_shortest(p.x_px) + ", " + format_shortest(p.y_px) + ") to (" +
               format_shortest(mm.x_mm) + ", " + format_shortest(mm.y_mm) + ") mm: not finite or beyond " + format_shortest(kMaxAbsMm) +
               " mm, not a plane in the arm's reach";
    }
  return std::nullopt;
}

std::optional<std::string> photo_size_problem(const Calibration& c, int width_px, int height_px) {
  if (!c.image_width_px || !c.image_height_px) return std::nullopt;
  if (*c.image_width_px == width_px && *c.image_height_px == height_px) return std::nullopt;
  return "the photo is " + std::to_string(width_px) + "x" + std::to_string(height_px) + " px but the calibration was made from a " +
         std::to_string(*c.image_width_px) + "x" + std::to_string(*c.image_height_px) +
         " px photo: the camera must not move or change between the calibration and the photos it maps";
}

double distance_outside_area_mm(const Calibration& c, geometry::PointMm p) {
  if (!c.area_mm) return 0;
  const auto& a = *c.area_mm;
  const double dx = std::max({a[0] - p.x_mm, 0.0, p.x_mm - a[2]}), dy = std::max({a[1] - p.y_mm, 0.0, p.y_mm - a[3]});
  return std::hypot(dx, dy);
}

std::optional<PointPx> mm_to_px(const Calibration& c, geometry::PointMm p) {
  const auto& h = c.px_to_mm;
  // Inverse by the adjugate.
  const double a = h[0], b = h[1], cc = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7], i = h[8];
  const double det = a * (e * i - f * hh) - b * (d * i - f * g) + cc * (d * hh - e * g);
  if (!(std::abs(det) > 1e-300)) return std::nullopt;
  const double inv[9] = {e * i - f * hh, cc * hh - b * i, b * f - cc * e,
                         f * g - d * i,  a * i - cc * g,  cc * d - a * f,
                         d * hh - e * g, b * g - a * hh,  a * e - b * d};
  const double x = inv[0] * p.x_mm + inv[1] * p.y_mm + inv[2];
  const double y = inv[3] * p.x_mm + inv[4] * p.y_mm + inv[5];
  const double w = inv[6] * p.x_mm + inv[7] * p.y_mm + inv[8];
  if (w == 0) return std::nullopt;
  return PointPx{x / w, y / w};
}

std::string canonical_text(const Calibration& c) {
  std::string out = "scara-calibration/1\nmodel=";
  out += to_string(c.model);
  out += "\npx_to_mm=";
  for (std::size_t i = 0; i < 9; ++i) {
    if (i) out += ",";
    out += format_shortest(c.px_to_mm[i]);
  }
  if (c.paper) {
    out += "\nm=" + format_shortest(c.paper->m) + "\nn=" + format_shortest(c.paper->n) + "\nk=" + format_shortest(c.paper->k) +
           "\nl=" + format_shortest(c.paper->l);
  }
  out += "\npoints=" + std::to_string(c.point_count);
  out += "\nrms_mm=" + format_shortest(c.rms_mm) + "\nmax_mm=" + format_shortest(c.max_mm);
  if (c.loo_rms_mm) out += "\nloo_rms_mm=" + format_shortest(*c.loo_rms_mm);
  if (c.loo_max_mm) out += "\nloo_max_mm=" + format_shortest(*c.loo_max_mm);
  if (c.area_mm)
    out += "\narea_mm=" + format_shortest((*c.area_mm)[0]) + "," + format_shortest((*c.area_mm)[1]) + "," +
           format_shortest((*c.area_mm)[2]) + "," + format_shortest((*c.area_mm)[3]);
  if (c.image_width_px && c.image_height_px)
    out += "\nimage_px=" + std::to_string(*c.image_width_px) + "x" + std::to_string(*c.image_height_px);
  out += "\n";
  return out;
}

std::string fingerprint(const Calibration& c) { return sha256_hex(canonical_text(c)); }

}  // namespace scara::compiler
