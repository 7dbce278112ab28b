#pragma once
// The real photos of samples/real-photos with the centre of every dot and marker
// (centres.json), and how many of them the vision stage finds.
#include <string>
#include <vector>

#include "compiler/vision/pipeline.hpp"

namespace scara::testing {

struct RealPhoto {
  std::string path;                          //!< under samples/real-photos, e.g. "cloudcv-bootstrap/acircles4x11_grid_01.png"
  std::vector<compiler::PointPx> centres_px; //!< every feature's centre, photo px
};

//! Every photo of centres.json, in its order.
std::vector<RealPhoto> real_photos(const std::string& samples_dir);

//! What the stage made of one photo.
struct RealPhotoScore {
  bool succeeded = false;   //!< the stage returned outlines (exit 0)
  std::string failure;      //!< its message otherwise
  int features = 0;         //!< centres in the truth
  int found = 0;            //!< centres with a kept outer ring whose centroid lies within kMatchPx
  int unmatched_rings = 0;  //!< kept outer rings whose centroid lies near no centre
};

//! A ring matches a centre when its centroid (area-weighted, photo px) lies within this.
inline constexpr double kMatchPx = 2.0;

//! Runs the stage as scara-cc does (the photo through `tone` first) with the photos' printed
//! scale (real-photos/scale-0.7mm.yaml) and scores it against the centres.
RealPhotoScore score_real_photo(const std::string& samples_dir, const RealPhoto& photo,
                                const compiler::VisionOptions& options, const compiler::ToneCurve& tone = {});

}  // namespace scara::testing
