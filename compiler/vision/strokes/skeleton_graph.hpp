#pragma once
// The topology of thin strokes (internal to the stroke finder): a binary mask thinned to a
// one-pixel skeleton, traced into chains of pixels between ends and junctions.
#include <opencv2/core/mat.hpp>

#include <vector>

namespace scara::compiler::vision {

//! Zhang-Suen thinning of a 0/255 CV_8U mask (8-connected one-pixel skeleton, 0/255).
cv::Mat thin(const cv::Mat& mask);

//! A junction: a cluster of skeleton pixels where three or more chains meet.
struct SkeletonNode {
  std::vector<cv::Point> pixels;
};

//! A chain of skeleton pixels. node_a / node_b are node indices, or -1 for a free end;
//! a closed loop has closed = true and no nodes.
struct SkeletonChain {
  std::vector<cv::Point> pixels;
  int node_a = -1;
  int node_b = -1;
  bool closed = false;
};

struct SkeletonGraph {
  std::vector<SkeletonNode> nodes;
  std::vector<SkeletonChain> chains;
};

//! Traces a skeleton (as thin() makes it) into chains. Deterministic: pixels are visited in
//! raster order.
SkeletonGraph trace_skeleton(const cv::Mat& skeleton);

}  // namespace scara::compiler::vision
