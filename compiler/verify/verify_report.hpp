#pragma once
// scara-verify's outputs as text: ERR.csv, SUMMARY.json and ERR.svg (deterministic).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compiler/verify/path_error.hpp"

namespace scara::compiler::verify {

//! `ring,s_mm,x_mm,y_mm,error_mm`, one row per intended point.
std::string error_csv(const Measurement& m);

//! The figures in one line: intended->ink, coverage within the band and the wide band, the ink's
//! distance to the path, stray ink.
std::string figures_line(const ErrorFigures& f, double band_mm);

//! What a person should look at, when anything: undrawn stretches, a drawing displaced whole,
//! stray ink. One "note (check the drawing): ..." line each.
std::optional<std::string> verdict(const Measurement& m);

//! SUMMARY.json: source ("photo" or "log"), band_mm, wide_band_mm, then ErrorFigures' fields for
//! the whole path and per ring.
std::string summary_json(const Measurement& m, const std::string& source);

//! The photo under the path panel: its bytes and where a mm point lands in it.
struct PhotoBackdrop {
  std::string mime;   //!< e.g. "image/jpeg"
  std::string bytes;
  int width_px = 0;
  int height_px = 0;
  std::function<std::optional<geometry::PointMm>(geometry::PointMm)> to_photo_px;  //!< x_mm,y_mm fields hold px
};

//! Left: error against arc length, one panel per ring (the paper's Fig. 11 form). Right: the
//! intended path coloured by error, the drawn paths over it, on the photo when one is given.
std::string error_svg(const Measurement& m, const std::vector<PathMm>& drawn, const std::string& title,
                      const std::optional<PhotoBackdrop>& photo);

}  // namespace scara::compiler::verify
