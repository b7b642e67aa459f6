// Corner snap for measurement clicks (issue 6 item 4): the one place the app calls the core's
// SnapCorner (metric/corner_snap.hpp, cv::cornerSubPix or a detected window's corner).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/metric/window_detector.hpp"

namespace plumbline::app {

struct SnappedClick {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  std::string note;  // where the snap came from, or why the click was kept as clicked
};

// The click moved to the corner near it (distorted pixels); the click itself, with a note, when
// there is no corner within reach. `windows`: detected on this image, or null.
SnappedClick SnapClickToCorner(const GrayImage& image, const Eigen::Vector2d& click_px,
                               const std::vector<DetectedWindow>* windows);

}  // namespace plumbline::app
