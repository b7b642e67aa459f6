#include "layout.hpp"

#include <algorithm>

namespace plumbline::app {

Layout ComputeLayout(float w, float h) {
  const float status_h = 28;
  const float left_w = std::clamp(0.2f * w, 260.0f, 380.0f);
  // The image panel is where the engineer measures: give it the larger share on wide windows.
  const float right_w = std::clamp(0.4f * w, 360.0f, 900.0f);
  const float strip_h = std::clamp(0.17f * h, 130.0f, 200.0f);
  const float body_h = std::max(h - status_h, 1.0f);
  Layout l;
  l.left = {0, 0, left_w, body_h};
  l.right = {std::max(w - right_w, left_w), 0, std::min(right_w, w - left_w), body_h};
  const float middle_w = std::max(l.right.x - left_w, 1.0f);
  l.strip = {left_w, std::max(body_h - strip_h, 0.0f), middle_w, std::min(strip_h, body_h)};
  l.view3d = {left_w, 0, middle_w, std::max(l.strip.y, 1.0f)};
  l.status = {0, body_h, w, status_h};
  return l;
}

}  // namespace plumbline::app
