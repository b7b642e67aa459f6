#include "app_state.hpp"

namespace plumbline::app {

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kInspect:
      return "inspect";
    case Mode::kMeasure:
      return "measure";
    case Mode::kRegister:
      return "register";
  }
  return "unknown";
}

Eigen::Vector2d ImageView::PixelFromMagnifier(const Eigen::Vector2d& s) const {
  const Eigen::Vector2d centre(magnifier.x + 0.5 * magnifier.width,
                               magnifier.y + 0.5 * magnifier.height);
  return magnifier_px + (s - centre) / magnification;
}

Eigen::Vector2d ImageView::MagnifierFromPixel(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d centre(magnifier.x + 0.5 * magnifier.width,
                               magnifier.y + 0.5 * magnifier.height);
  return centre + (px - magnifier_px) * magnification;
}

}  // namespace plumbline::app
