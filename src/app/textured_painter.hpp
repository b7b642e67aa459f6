// Draws the fly-through's 3D view (issue 7 item 5): the textured model — the region's planes as
// quads, the atlas as one texture — through the fly camera, into the view's rectangle.
//
// The CAD model is not drawn behind it: the textured planes are the as-built facades, a few
// centimetres off the design's faces, so the two would z-fight, and the CAD's proud elements
// (columns and slab edges without a plane of their own) would hide the texels that show them as
// built. What the window shows is then exactly the textured model, the same picture the texture
// module's ray tracer makes (TexturedModelRenderer), which the GUI test checks frame by frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

#include "app_state.hpp"
#include "gl_mesh.hpp"
#include "gl_program.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline::app {

// Background of the fly-through view: a light sky, unlike the inspection view's grey.
inline constexpr float kFlyBackgroundRgb[3] = {0.56f, 0.66f, 0.76f};

class TexturedPainter {
 public:
  TexturedPainter() = default;
  ~TexturedPainter();
  TexturedPainter(const TexturedPainter&) = delete;
  TexturedPainter& operator=(const TexturedPainter&) = delete;

  // Compiles shaders/textured.*; errors name the file.
  Status Setup(const std::filesystem::path& shader_dir);
  // The quads and the atlas. An atlas larger than the GL's largest texture is halved until it
  // fits (texture coordinates are relative, so they stay valid); the returned note says so.
  std::string Upload(const TexturedModel& model);
  void Drop() { uploaded_ = false; }
  bool uploaded() const { return uploaded_; }
  // framebuffer_scale: framebuffer pixels per screen pixel (HiDPI).
  void Render(const AppState& state, int framebuffer_height, float framebuffer_scale);

 private:
  std::unique_ptr<GlProgram> program_;
  std::unique_ptr<GlMesh> quads_;
  GLuint atlas_ = 0;
  bool uploaded_ = false;
};

}  // namespace plumbline::app
