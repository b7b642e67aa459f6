#include "textured_painter.hpp"

#include <algorithm>
#include <cstdio>

namespace plumbline::app {
namespace {

// Attribute locations, as in shaders/textured.vert.
constexpr GLuint kPosition = 0, kUv = 1;

// Half size, each texel the mean of 2x2 (the last row or column repeated for odd sizes).
std::vector<std::uint8_t> HalveRgb(const std::vector<std::uint8_t>& rgb, int w, int h, int* out_w,
                                   int* out_h) {
  *out_w = std::max(1, (w + 1) / 2);
  *out_h = std::max(1, (h + 1) / 2);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(*out_w) * *out_h * 3);
  for (int y = 0; y < *out_h; ++y)
    for (int x = 0; x < *out_w; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int sx = std::min(2 * x + dx, w - 1), sy = std::min(2 * y + dy, h - 1);
            sum += rgb[(static_cast<std::size_t>(sy) * w + sx) * 3 + c];
          }
        out[(static_cast<std::size_t>(y) * *out_w + x) * 3 + c] =
            static_cast<std::uint8_t>((sum + 2) / 4);
      }
  return out;
}

}  // namespace

TexturedPainter::~TexturedPainter() {
  if (atlas_) glDeleteTextures(1, &atlas_);
}

Status TexturedPainter::Setup(const std::filesystem::path& dir) {
  Result<std::unique_ptr<GlProgram>> program =
      GlProgram::FromFiles(dir / "textured.vert", dir / "textured.frag");
  if (!program.ok()) return program.error();
  program_ = std::move(*program);
  quads_ = std::make_unique<GlMesh>();
  glGenTextures(1, &atlas_);
  return Ok{};
}

std::string TexturedPainter::Upload(const TexturedModel& model) {
  std::vector<float> positions, uvs;
  for (const TexturedPlane& p : model.planes) {
    // The triangles the CPU renderer and the writers use (MeshOf: the rectangle less its holes).
    const ChartMesh mesh = MeshOf(p);
    for (const Eigen::Vector3i& t : mesh.triangles)
      for (int i : {t[0], t[1], t[2]}) {
        for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(mesh.positions[i][k]));
        uvs.push_back(static_cast<float>(mesh.uvs[i].x()));
        uvs.push_back(static_cast<float>(mesh.uvs[i].y()));
      }
  }
  quads_->SetFloats(kPosition, 3, positions);
  quads_->SetFloats(kUv, 2, uvs);

  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  int w = model.atlas_width, h = model.atlas_height, halvings = 0;
  const std::vector<std::uint8_t>* rgb = &model.atlas_rgb;
  std::vector<std::uint8_t> smaller;
  while ((w > max_size || h > max_size) && w > 1 && h > 1) {
    int sw = 0, sh = 0;
    smaller = HalveRgb(*rgb, w, h, &sw, &sh);
    rgb = &smaller;
    w = sw;
    h = sh;
    ++halvings;
  }
  glBindTexture(GL_TEXTURE_2D, atlas_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb->data());
  // Mip-maps for distant facades; the charts' padding keeps them from bleeding (docs/texture.md).
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  uploaded_ = true;
  if (halvings == 0) return {};
  char note[160];
  std::snprintf(note, sizeof(note),
                "the atlas (%dx%d) exceeds this GL's %d px textures: shown at %dx%d",
                model.atlas_width, model.atlas_height, max_size, w, h);
  return note;
}

void TexturedPainter::Render(const AppState& s, int framebuffer_height, float scale) {
  const ScreenRect& v = s.view3d;
  const GLint x = static_cast<GLint>(v.x * scale);
  const GLint y = static_cast<GLint>(framebuffer_height - (v.y + v.height) * scale);
  const GLsizei w = static_cast<GLsizei>(v.width * scale),
                h = static_cast<GLsizei>(v.height * scale);
  glViewport(x, y, w, h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, w, h);
  glClearColor(kFlyBackgroundRgb[0], kFlyBackgroundRgb[1], kFlyBackgroundRgb[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (uploaded_) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // the quads are seen from both sides, as in the .glb (double-sided)
    glDisable(GL_BLEND);
    program_->Use();
    program_->Set("u_clip_from_cad", glm::mat4(s.fly.camera.ClipFromCad(v)));
    program_->Set("u_atlas", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, atlas_);
    quads_->Draw(GL_TRIANGLES);
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisable(GL_DEPTH_TEST);
  }
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace plumbline::app
