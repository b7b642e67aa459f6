#include "corner_snap_hook.hpp"

#include <cstdio>

#include "plumbline/metric/corner_snap.hpp"

namespace plumbline::app {

SnappedClick SnapClickToCorner(const GrayImage& image, const Eigen::Vector2d& click_px,
                               const std::vector<DetectedWindow>* windows) {
  const CornerSnap snap = SnapCorner(image, click_px, CornerSnapOptions{}, windows);
  if (!snap.ok) return {click_px, "no corner to snap to (" + snap.error + "); kept as clicked"};
  char note[128];
  std::snprintf(note, sizeof(note), "snapped %.2f px to a %s", snap.shift_px, snap.source.c_str());
  return {snap.pixel, note};
}

}  // namespace plumbline::app
