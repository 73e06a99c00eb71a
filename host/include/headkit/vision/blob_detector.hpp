// SPDX-License-Identifier: MIT
// Finding a bright target in a grey image (OpenCV): the pixels above a threshold grouped
// into connected blobs, the blob chosen (the largest, or the nearest to where the target
// was expected), and its centre refined to sub-pixel by the centroid of each pixel's
// coverage: its grey level between the blob's surround and its peak. Pure; no state.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "headkit/camera.hpp"

namespace headkit::vision {

struct BlobDetectorOptions {
  double threshold = 200;      // grey level a target pixel exceeds
  double min_area_px = 3;      // smaller blobs are noise
  double max_area_px = 40000;  // larger ones are not a target (a bright wall)
};

struct BlobDetection {
  Pixel centre_px;       // sub-pixel, measured (distorted) pixels, camera.hpp's convention
  double area_px = 0;    // pixels above the threshold
  double radius_px = 0;  // of the disc of the blob's coverage
};

// The blob nearest to `expected_px` when given, else the largest; nullopt when there is
// none within the area bounds. InvalidArgument unless `grey` is a non-empty CV_8UC1.
std::optional<BlobDetection> detect_bright_blob(const cv::Mat& grey, const BlobDetectorOptions& options = {},
                                                const std::optional<Pixel>& expected_px = std::nullopt);

}  // namespace headkit::vision
