#include "compiler/vision/strokes/skeleton_graph.hpp"

#include <opencv2/imgproc.hpp>

#include <array>

namespace scara::compiler::vision {
namespace {

// Neighbours clockwise from north: N, NE, E, SE, S, SW, W, NW.
const std::array<cv::Point, 8> kRing = {cv::Point{0, -1}, {1, -1}, {1, 0}, {1, 1},
                                            {0, 1},           {-1, 1}, {-1, 0}, {-1, -1}};
// The same offsets, the 4-neighbours first: tracing prefers them so a staircase is walked
// pixel by pixel instead of cut at its corners.
const std::array<cv::Point, 8> kTraceOrder = {cv::Point{1, 0}, {0, 1}, {-1, 0}, {0, -1},
                                                  {1, 1},          {-1, 1}, {-1, -1}, {1, -1}};

bool set_at(const cv::Mat& m, cv::Point p) {
  return p.x >= 0 && p.y >= 0 && p.x < m.cols && p.y < m.rows && m.at<unsigned char>(p) != 0;
}

// Number of 0 -> 1 transitions around the pixel (1: an end, 2: on a line, >= 3: a junction).
int crossings(const cv::Mat& m, cv::Point p) {
  int count = 0;
  for (std::size_t i = 0; i < 8; ++i)
    if (!set_at(m, p + kRing[i]) && set_at(m, p + kRing[(i + 1) % 8])) ++count;
  return count;
}

// Runs of skeleton pixels on the square ring two pixels from p (16 pixels, in order round it).
int branches_two_away(const cv::Mat& m, cv::Point p) {
  std::array<bool, 16> on{};
  std::size_t i = 0;
  for (int x = -2; x < 2; ++x) on[i++] = set_at(m, p + cv::Point{x, -2});
  for (int y = -2; y < 2; ++y) on[i++] = set_at(m, p + cv::Point{2, y});
  for (int x = 2; x > -2; --x) on[i++] = set_at(m, p + cv::Point{x, 2});
  for (int y = 2; y > -2; --y) on[i++] = set_at(m, p + cv::Point{-2, y});
  int runs = 0;
  for (std::size_t k = 0; k < 16; ++k) runs += on[k] && !on[(k + 15) % 16];
  return runs;
}

}  // namespace

cv::Mat thin(const cv::Mat& mask) {
  cv::Mat img;
  cv::copyMakeBorder(mask, img, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  img /= 255;
  std::vector<cv::Point> marked;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      marked.clear();
      for (int y = 1; y < img.rows - 1; ++y) {
        const unsigned char* up = img.ptr<unsigned char>(y - 1);
        const unsigned char* row = img.ptr<unsigned char>(y);
        const unsigned char* down = img.ptr<unsigned char>(y + 1);
        for (int x = 1; x < img.cols - 1; ++x) {
          if (!row[x]) continue;
          const int p2 = up[x], p3 = up[x + 1], p4 = row[x + 1], p5 = down[x + 1];
          const int p6 = down[x], p7 = down[x - 1], p8 = row[x - 1], p9 = up[x - 1];
          const int b = p2 + p3 + p4 + p5 + p6 + p7 + p8 + p9;
          if (b < 2 || b > 6) continue;
          const int a = (!p2 && p3) + (!p3 && p4) + (!p4 && p5) + (!p5 && p6) + (!p6 && p7) + (!p7 && p8) +
                        (!p8 && p9) + (!p9 && p2);
          if (a != 1) continue;
          const bool keep = pass == 0 ? (p2 * p4 * p6 != 0 || p4 * p6 * p8 != 0)
                                      : (p2 * p4 * p8 != 0 || p2 * p6 * p8 != 0);
          if (!keep) marked.emplace_back(x, y);
        }
      }
      for (const cv::Point& p : marked) img.at<unsigned char>(p) = 0;
      changed = changed || !marked.empty();
    }
  }
  return img(cv::Rect(1, 1, mask.cols, mask.rows)) * 255;
}

SkeletonGraph trace_skeleton(const cv::Mat& skeleton) {
  SkeletonGraph graph;
  // Junction pixels, grouped into nodes by 8-connectivity.
  cv::Mat junction = cv::Mat::zeros(skeleton.size(), CV_8U);
  std::vector<cv::Point> ends;
  for (int y = 0; y < skeleton.rows; ++y)
    for (int x = 0; x < skeleton.cols; ++x) {
      if (!skeleton.at<unsigned char>(y, x)) continue;
      const int c = crossings(skeleton, {x, y});
      int neighbours = 0;
      for (const cv::Point& d : kRing) neighbours += set_at(skeleton, cv::Point{x, y} + d);
      // Three branches around it, or, in a knot the thinning left where lines cross (no pixel
      // there shows three branches next to it), three branches two pixels away.
      if (c >= 3 || (neighbours >= 3 && branches_two_away(skeleton, {x, y}) >= 3)) junction.at<unsigned char>(y, x) = 255;
      else if (c == 1) ends.emplace_back(x, y);
    }
  cv::Mat node_of;
  const int labels = cv::connectedComponents(junction, node_of, 8, CV_32S);
  graph.nodes.resize(static_cast<std::size_t>(std::max(0, labels - 1)));
  for (int y = 0; y < skeleton.rows; ++y)
    for (int x = 0; x < skeleton.cols; ++x)
      if (const int n = node_of.at<int>(y, x); n > 0) graph.nodes[static_cast<std::size_t>(n - 1)].pixels.emplace_back(x, y);

  cv::Mat visited = cv::Mat::zeros(skeleton.size(), CV_8U);
  auto node_at = [&](cv::Point p) { return set_at(junction, p) ? node_of.at<int>(p) - 1 : -1; };
  auto trace = [&](cv::Point start, int from_node) {
    SkeletonChain chain;
    chain.node_a = from_node;
    chain.pixels.push_back(start);
    visited.at<unsigned char>(start) = 1;
    cv::Point current = start;
    for (;;) {
      int reached = -1;
      for (const cv::Point& d : kTraceOrder) {
        const int n = node_at(current + d);
        if (n >= 0 && (n != from_node || chain.pixels.size() >= 3)) {
          reached = n;
          break;
        }
      }
      if (reached >= 0) {
        chain.node_b = reached;
        break;
      }
      bool moved = false;
      for (const cv::Point& d : kTraceOrder) {
        const cv::Point q = current + d;
        if (set_at(skeleton, q) && !set_at(junction, q) && !visited.at<unsigned char>(q)) {
          visited.at<unsigned char>(q) = 1;
          chain.pixels.push_back(q);
          current = q;
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    return chain;
  };

  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    for (std::size_t i = 0; i < graph.nodes[n].pixels.size(); ++i)
      for (const cv::Point& d : kTraceOrder) {
        const cv::Point q = graph.nodes[n].pixels[i] + d;
        if (set_at(skeleton, q) && !set_at(junction, q) && !visited.at<unsigned char>(q))
          graph.chains.push_back(trace(q, static_cast<int>(n)));
      }
  for (const cv::Point& e : ends)
    if (!visited.at<unsigned char>(e)) graph.chains.push_back(trace(e, -1));
  // What is left are loops without ends or junctions (a junction's own pixels are no chain).
  for (int y = 0; y < skeleton.rows; ++y)
    for (int x = 0; x < skeleton.cols; ++x) {
      const cv::Point p{x, y};
      if (!set_at(skeleton, p) || set_at(junction, p) || visited.at<unsigned char>(p)) continue;
      SkeletonChain loop = trace(p, -1);
      const cv::Point gap = loop.pixels.back() - loop.pixels.front();
      loop.closed = loop.pixels.size() >= 3 && std::abs(gap.x) <= 1 && std::abs(gap.y) <= 1;
      graph.chains.push_back(std::move(loop));
    }
  return graph;
}

}  // namespace scara::compiler::vision
