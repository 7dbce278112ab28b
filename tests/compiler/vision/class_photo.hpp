#pragma once
// Shared by the property tests over the part classes: a class's shapes photographed, and the
// outlines the pipeline finds in the photo.
#include <gtest/gtest.h>

#include <vector>

#include "compiler/outline/outlines_mm.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler::testing_kit {

struct Photo {
  ContourResult result;                  //!< empty when the pipeline failed (a test failure)
  std::vector<geometry::ShapeMm> truth;  //!< the shapes photographed
};

inline Photo run(std::vector<geometry::ShapeMm> shapes, const scara::testing::Imaging& imaging, int seed,
                 VisionOptions options = {}) {
  const scara::testing::SyntheticScene scene = scara::testing::class_scene(std::move(shapes), imaging, seed);
  auto r = extract_outlines(scara::testing::render(scene), scara::testing::truth_calibration(scene), scene.lens, options);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return {r ? *r : ContourResult{}, scene.shapes_mm};
}

}  // namespace scara::compiler::testing_kit
