// An RGBA8 2D texture, for keyframe images and thumbnails shown through ImGui. Magnification is
// nearest-neighbour on purpose: zoomed in, the engineer sees the pixels that will be measured.
#pragma once

#include <epoxy/gl.h>

#include <cstdint>
#include <vector>

namespace plumbline::app {

class GlTexture {
 public:
  GlTexture();
  ~GlTexture();
  GlTexture(const GlTexture&) = delete;
  GlTexture& operator=(const GlTexture&) = delete;

  // rgba: width * height * 4 bytes, rows top to bottom.
  void Upload(int width, int height, const std::vector<std::uint8_t>& rgba);
  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // ImGui's handle for this texture (the OpenGL backend takes the texture name).
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<std::intptr_t>(id_)); }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace plumbline::app
