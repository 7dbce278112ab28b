// Threshold sanity checks (see threshold_check.hpp).
#include "compiler/vision/checks/threshold_check.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "compiler/vision/mask/mask.hpp"
#include "compiler/vision/mask/mid_level_mask.hpp"

namespace scara::compiler::vision {
namespace {

constexpr int kRoom = 10;  // px around an object for its ground ring (object_levels needs 9)

cv::Rect with_room(cv::Rect box, const cv::Mat& image) {
  return cv::Rect(box.x - kRoom, box.y - kRoom, box.width + 2 * kRoom, box.height + 2 * kRoom) &
         cv::Rect(0, 0, image.cols, image.rows);
}

std::string mode_text(ThresholdMode mode) { return mode == ThresholdMode::kHls ? "hls/paper" : threshold_name(mode); }

}  // namespace

ThresholdCheck threshold_warnings(const cv::Mat& photo, const cv::Mat& grey, const cv::Mat& mask,
                                            const std::vector<KeptObject>& kept, const VisionOptions& options,
                                            double min_area_px) {
  ThresholdCheck check;
  std::vector<std::string>& notes = check.notes;
  const std::string mode = "threshold " + mode_text(options.threshold);
  const ThresholdMode second = options.threshold == ThresholdMode::kAuto ? ThresholdMode::kOtsu : ThresholdMode::kAuto;
  const std::string better = threshold_name(second);
  // Kept objects against their own ground.
  int flat = 0, strongest = 0;
  std::string flat_numbers;
  std::vector<std::pair<int, int>> contrasts;  // object number, contrast
  for (const KeptObject& k : kept) {
    const cv::Rect around = with_room(cv::boundingRect(k.outer), grey);
    cv::Mat object = cv::Mat::zeros(around.size(), CV_8U);
    cv::drawContours(object, std::vector<std::vector<cv::Point>>{k.outer}, 0, 255, cv::FILLED, cv::LINE_8, cv::noArray(),
                     0, -around.tl());
    object &= mask(around);  // its own pixels: not the ground in its holes (a marker's white bits)
    const ObjectLevels levels = object_levels(grey(around), object);
    // Closely spaced features (a marker board) put their neighbours in each other's ground ring,
    // whose spread then passes a fifth of their contrast: flat for the note, still parts.
    if (levels.object_level < 0 || levels.ground_level < 0 || levels.contrast() < std::max(8.0, 2 * levels.ground_noise))
      check.flat_objects.push_back(k.number);
    if (!levels.stands_out()) {
      if (flat < 8) flat_numbers += (flat ? ", " : "") + std::to_string(k.number);
      if (flat++ == 8) flat_numbers += ", ...";
      continue;
    }
    contrasts.emplace_back(k.number, levels.contrast());
    strongest = std::max(strongest, levels.contrast());
  }
  if (flat > 0)
    notes.push_back(mode + ": " + std::to_string(flat) + " of " + std::to_string(kept.size()) + " objects (" +
                    flat_numbers + ") hardly differ from the ground around them (contrast under 8 grey levels or 5 times the "
                    "ground's noise): the mask follows background texture or lighting, not parts; try " +
                    (options.threshold == ThresholdMode::kAuto ? std::string("--threshold grey:T between the parts' and the ground's level")
                                                               : std::string("--threshold auto")));
  for (const auto& [number, contrast] : contrasts)
    if (4 * contrast < strongest)
      notes.push_back(mode + ": object " + std::to_string(number) + " has an edge contrast of " +
                      std::to_string(contrast) + " grey levels, under a quarter of the strongest object's " +
                      std::to_string(strongest) + ": a shadow or a stain, or a part the threshold barely sees");
  // Objects a second mode finds that this mask misses.
  VisionOptions other = options;
  other.threshold = second;
  const ObjectMask other_mask = object_mask(photo, grey, other);
  cv::Mat labels, boxes, centroids;
  const int count = cv::connectedComponentsWithStats(other_mask.mask, labels, boxes, centroids, 8, CV_32S);
  std::vector<bool> in_mask(static_cast<std::size_t>(count), false);  // the second mask's pieces the mask has pixels of
  for (int y = 0; y < labels.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    const std::uint8_t* set = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (set[x]) in_mask[static_cast<std::size_t>(label[x])] = true;
  }
  constexpr int kMaxChecked = 200;  // more than this: the second mask is texture itself
  int missed = 0, checked = 0;
  cv::Point first_missed;
  for (int label = 1; label < count && checked <= kMaxChecked; ++label) {
    const cv::Rect box(boxes.at<int>(label, cv::CC_STAT_LEFT), boxes.at<int>(label, cv::CC_STAT_TOP),
                       boxes.at<int>(label, cv::CC_STAT_WIDTH), boxes.at<int>(label, cv::CC_STAT_HEIGHT));
    if (boxes.at<int>(label, cv::CC_STAT_AREA) < min_area_px) continue;
    if (box.x <= 0 || box.y <= 0 || box.x + box.width >= grey.cols || box.y + box.height >= grey.rows) continue;
    ++checked;
    if (in_mask[static_cast<std::size_t>(label)]) continue;
    const cv::Rect around = with_room(box, grey);
    const ObjectLevels levels = object_levels(grey(around), labels(around) == label);
    if (!levels.stands_out()) continue;
    if (missed++ == 0) first_missed = {cvRound(centroids.at<double>(label, 0)), cvRound(centroids.at<double>(label, 1))};
  }
  if (missed > 0 && checked <= kMaxChecked)
    notes.push_back(mode + " misses " + std::to_string(missed) + " object" + (missed > 1 ? "s" : "") +
                    " that --threshold " + better + " finds (the first near px " + std::to_string(first_missed.x) + "," +
                    std::to_string(first_missed.y) + "): use --threshold " + better);
  return check;
}

}  // namespace scara::compiler::vision
