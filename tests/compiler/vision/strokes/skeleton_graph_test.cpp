// The stroke finder's skeleton graph: a crossing is one junction with its four branches.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "compiler/vision/strokes/skeleton_graph.hpp"

namespace scara::compiler::vision {
namespace {

TEST(SkeletonGraph, ACrossingIsOneJunctionOfFourBranches) {
  for (int width : {1, 3, 5}) {
    cv::Mat mask = cv::Mat::zeros(61, 61, CV_8U);
    cv::line(mask, {5, 30}, {55, 30}, 255, width);
    cv::line(mask, {30, 5}, {30, 55}, 255, width);
    const SkeletonGraph graph = trace_skeleton(thin(mask));
    ASSERT_EQ(graph.nodes.size(), 1u) << "width " << width;
    int degree = 0;
    for (const SkeletonChain& chain : graph.chains) {
      EXPECT_GE(chain.pixels.size(), 10u) << "width " << width;  // no one-pixel chain inside the junction
      degree += (chain.node_a == 0) + (chain.node_b == 0);
    }
    EXPECT_EQ(graph.chains.size(), 4u) << "width " << width;
    EXPECT_EQ(degree, 4) << "width " << width;
  }
}

}  // namespace
}  // namespace scara::compiler::vision
