// SPDX-License-Identifier: MIT
#include "headkit/vision/blob_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "headkit/angles.hpp"
#include "headkit/error.hpp"

namespace headkit::vision {

std::optional<BlobDetection> detect_bright_blob(const cv::Mat& grey, const BlobDetectorOptions& options,
                                                const std::optional<Pixel>& expected_px) {
  if (grey.empty() || grey.type() != CV_8UC1) throw InvalidArgument("blob detector: the image is not 8-bit grey");
  cv::Mat mask, labels, stats, centroids;
  cv::threshold(grey, mask, options.threshold, 255, cv::THRESH_BINARY);
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1;
  double best_score = 0;
  for (int label = 1; label < count; ++label) {  // 0: the background
    const double area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area_px || area > options.max_area_px) continue;
    const Pixel c(centroids.at<double>(label, 0), centroids.at<double>(label, 1));
    const double score = expected_px ? -(c - *expected_px).norm() : area;
    if (best < 0 || score > best_score) best = label, best_score = score;
  }
  if (best < 0) return std::nullopt;

  // The surround: the median grey level of a 3-pixel ring just outside the blob's box.
  const int margin = 3;
  const int x0 = std::max(stats.at<int>(best, cv::CC_STAT_LEFT) - margin, 0);
  const int y0 = std::max(stats.at<int>(best, cv::CC_STAT_TOP) - margin, 0);
  const int x1 = std::min(stats.at<int>(best, cv::CC_STAT_LEFT) + stats.at<int>(best, cv::CC_STAT_WIDTH) + margin,
                          grey.cols);
  const int y1 = std::min(stats.at<int>(best, cv::CC_STAT_TOP) + stats.at<int>(best, cv::CC_STAT_HEIGHT) + margin,
                          grey.rows);
  std::vector<uint8_t> ring;
  double peak = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const bool inside = x >= x0 + margin && x < x1 - margin && y >= y0 + margin && y < y1 - margin;
      const uint8_t g = grey.at<uint8_t>(y, x);
      if (!inside) ring.push_back(g);
      if (labels.at<int>(y, x) == best) peak = std::max(peak, static_cast<double>(g));
    }
  }
  double surround = 0;
  if (!ring.empty()) {
    std::nth_element(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(ring.size() / 2), ring.end());
    surround = ring[ring.size() / 2];
  }
  // Coverage-weighted centroid over the box: the blob's pixels and its soft edge. Pixels
  // of other blobs are left out, and the weight is clipped to 0..1.
  const double span = std::max(peak - surround, 1.0);
  double sum_w = 0, sum_x = 0, sum_y = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const int label = labels.at<int>(y, x);
      if (label != 0 && label != best) continue;
      const double w = std::clamp((grey.at<uint8_t>(y, x) - surround) / span, 0.0, 1.0);
      // Background texture brighter than the surround's median is not the target: outside
      // the blob, count only pixels next to it (its anti-aliased edge).
      if (label == 0) {
        bool touches = false;
        for (int dy = -1; dy <= 1 && !touches; ++dy) {
          for (int dx = -1; dx <= 1 && !touches; ++dx) {
            const int yy = y + dy, xx = x + dx;
            touches = yy >= 0 && yy < grey.rows && xx >= 0 && xx < grey.cols && labels.at<int>(yy, xx) == best;
          }
        }
        if (!touches) continue;
      }
      sum_w += w;
      sum_x += w * x;
      sum_y += w * y;
    }
  }
  BlobDetection d;
  d.area_px = stats.at<int>(best, cv::CC_STAT_AREA);
  d.centre_px = sum_w > 0 ? Pixel(sum_x / sum_w, sum_y / sum_w)
                          : Pixel(centroids.at<double>(best, 0), centroids.at<double>(best, 1));
  d.radius_px = std::sqrt(sum_w / kPi);
  return d;
}

}  // namespace headkit::vision
