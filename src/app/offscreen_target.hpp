// An offscreen colour and depth target the 3D view is drawn into at reduced resolution while its
// camera moves, then scaled up into the window (Layers::motion_divisor).
#pragma once

#include <epoxy/gl.h>

namespace plumbline::app {

class OffscreenTarget {
 public:
  OffscreenTarget() = default;
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;
  ~OffscreenTarget();

  // Binds the target for drawing at width x height pixels (made or resized as needed), viewport
  // set; false when the driver cannot make it complete (the caller then draws at full size).
  bool Bind(int width, int height);
  // Scales the target's colour up into (x, y, width, height) of the window's framebuffer
  // (bilinear) and binds the window's framebuffer again.
  void BlitTo(int x, int y, int width, int height) const;

 private:
  void Release();

  GLuint framebuffer_ = 0, colour_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace plumbline::app
