// The speed floor for scara-cc: the least a photo compiler must do — decode the JPEG (with the
// compiler's photo reader), threshold it, trace its outlines — in a process linked exactly like
// scara-cc (scara::compiler, so the same shared libraries load at start-up). bench_scara_cc.sh
// compares the two.
//   scara-cc-floor PHOTO    prints the number of outlines
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "compiler/vision/photo/photo_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: scara-cc-floor PHOTO\n";
    return 2;
  }
  const auto loaded = scara::compiler::load_photo(argv[1]);
  if (!loaded) return 3;
  const cv::Mat& photo = *loaded;
  cv::Mat grey, mask;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::cout << contours.size() << " outlines\n";
  return 0;
}
