#include "model_painter.hpp"
#include "glm_eigen.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

namespace plumbline::app {
namespace {

// Attribute locations, as in shaders/mesh.vert and shaders/color.vert.
constexpr GLuint kPosition = 0, kNormal = 1, kColor = 2, kElement = 3;

void Push(std::vector<float>& v, const Eigen::Vector3d& p) {
  v.insert(v.end(),
           {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
}

void PushColor(std::vector<float>& v, float r, float g, float b, std::size_t times) {
  for (std::size_t i = 0; i < times; ++i) v.insert(v.end(), {r, g, b});
}

}  // namespace

Status ModelPainter::Setup(const std::filesystem::path& dir) {
  Result<std::unique_ptr<GlProgram>> mesh =
      GlProgram::FromFiles(dir / "mesh.vert", dir / "mesh.frag");
  if (!mesh.ok()) return mesh.error();
  Result<std::unique_ptr<GlProgram>> color =
      GlProgram::FromFiles(dir / "color.vert", dir / "color.frag");
  if (!color.ok()) return color.error();
  mesh_program_ = std::move(*mesh);
  color_program_ = std::move(*color);
  triangles_ = std::make_unique<GlMesh>();
  edges_ = std::make_unique<GlMesh>();
  points_ = std::make_unique<GlMesh>();
  frustums_ = std::make_unique<GlMesh>();
  marker_ = std::make_unique<GlMesh>();
  return Ok{};
}

void ModelPainter::Upload(const ModelMesh& mesh, const SpatialDatabase* db) {
  triangles_->SetFloats(kPosition, 3, mesh.positions);
  triangles_->SetFloats(kNormal, 3, mesh.normals);
  triangles_->SetFloats(kColor, 3, mesh.colors);
  triangles_->SetInts(kElement, mesh.element_ids);
  edges_->SetFloats(kPosition, 3, mesh.edge_positions);
  std::vector<float> edge_colors;
  PushColor(edge_colors, 0.18f, 0.19f, 0.22f, mesh.edge_positions.size() / 3);
  edges_->SetFloats(kColor, 3, edge_colors);

  std::vector<float> positions, colors;
  if (db) {
    // A fixed shuffle, so that the first N points drawn under a budget are an even subsample.
    const std::vector<Eigen::Vector3d>& points = db->project().point_in_cad;
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), std::mt19937(20261224u));
    for (std::size_t i : order) Push(positions, points[i]);
    PushColor(colors, 0.10f, 0.62f, 0.32f, points.size());
    // Frustums a few percent of the model's size: visible, not cluttering.
    frustum_depth_m_ = std::max(0.04 * db->cad().Bounds().diagonal().norm(), 0.2);
  }
  points_->SetFloats(kPosition, 3, positions);
  points_->SetFloats(kColor, 3, colors);
  frustums_->SetFloats(kPosition, 3, {});
  frustums_->SetFloats(kColor, 3, {});
  frustums_shown_ = -2;
  uploaded_ = true;
}

void ModelPainter::UploadFrustums(const SpatialDatabase& db, int shown_index) {
  std::vector<float> positions, colors;
  const std::vector<Rigid3d>& cam_from_cad = db.project().keyframe_cam_from_cad;
  for (std::size_t k = 0; k < cam_from_cad.size(); ++k) {
    const Camera& camera = db.CameraOf(k);
    const Rigid3d cad_from_cam = cam_from_cad[k].inverse();
    const Eigen::Vector3d centre = cad_from_cam.translation;
    const Eigen::Vector2d image_corners[4] = {{-0.5, -0.5},
                                              {camera.width - 0.5, -0.5},
                                              {camera.width - 0.5, camera.height - 0.5},
                                              {-0.5, camera.height - 0.5}};
    Eigen::Vector3d corner_in_cad[4];
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d ray_in_cam = camera.RayFromPixel(image_corners[c]);
      corner_in_cad[c] = cad_from_cam * (ray_in_cam * (frustum_depth_m_ / ray_in_cam.z()));
    }
    for (int c = 0; c < 4; ++c) {
      Push(positions, centre);
      Push(positions, corner_in_cad[c]);
      Push(positions, corner_in_cad[c]);
      Push(positions, corner_in_cad[(c + 1) % 4]);
    }
    const bool shown = static_cast<int>(k) == shown_index;
    PushColor(colors, shown ? 1.0f : 0.25f, shown ? 0.2f : 0.35f, shown ? 0.6f : 0.85f, 16);
  }
  frustums_->SetFloats(kPosition, 3, positions);
  frustums_->SetFloats(kColor, 3, colors);
  frustums_shown_ = shown_index;
}

void ModelPainter::UploadMarker(const AppState& s) {
  std::vector<float> positions, colors;
  if (s.has_selection) {
    // A 3D cross, sized to a fixed fraction of the view distance so it stays visible.
    const Eigen::Vector3d v = s.selection.snapped_vertex;
    const double r = 0.015 * s.camera.distance();
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[axis] = r;
      Push(positions, v - d);
      Push(positions, v + d);
    }
    Push(positions, v);  // the dot at the centre
    PushColor(colors, 0.85f, 0.05f, 0.15f, 7);
  }
  marker_->SetFloats(kPosition, 3, positions);
  marker_->SetFloats(kColor, 3, colors);
}

void ModelPainter::SetElementTextures(const AppState& s) {
  // The inspection region, tinted (region_mask.hpp; texture unit 1, ImGui keeps unit 0).
  region_mask_.Sync(s);
  region_mask_.Bind(1);
  mesh_program_->Set("u_region_mask", 1);
  mesh_program_->Set("u_region_elements", region_mask_.element_count());
  mesh_program_->Set("u_region_tint",
                     glm::vec3(kRegionTintRgb[0], kRegionTintRgb[1], kRegionTintRgb[2]));
  // The windows' deviation colours after Inspect all (element_colors.hpp; texture unit 2).
  element_colors_.Sync(s);
  element_colors_.Bind(2);
  mesh_program_->Set("u_element_colors", 2);
  mesh_program_->Set("u_colored_elements", element_colors_.element_count());
}

int ModelPainter::Render(const AppState& s, int framebuffer_height, float scale) {
  const ScreenRect& v = s.view3d;
  const GLint x = static_cast<GLint>(v.x * scale);
  const GLint y = static_cast<GLint>(framebuffer_height - (v.y + v.height) * scale);
  const GLsizei w = static_cast<GLsizei>(v.width * scale),
                h = static_cast<GLsizei>(v.height * scale);
  const CadModel* cad = s.db ? &s.db->cad() : s.wizard.session ? &s.wizard.session->cad : nullptr;
  // While the camera moves, at a fraction of the resolution into the offscreen target.
  const int divisor = uploaded_ && cad ? ViewDivisor(s.view_moving, s.layers) : 1;
  const bool reduced =
      divisor > 1 && reduced_.Bind(std::max(1, w / divisor), std::max(1, h / divisor));
  if (!reduced) {
    glViewport(x, y, w, h);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, w, h);
  }
  glClearColor(0.30f, 0.33f, 0.37f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (uploaded_ && cad) Draw(s, *cad, scale / (reduced ? divisor : 1), reduced ? divisor : 1);
  glDisable(GL_SCISSOR_TEST);
  if (reduced) reduced_.BlitTo(x, y, w, h);
  return reduced ? divisor : 1;
}

void ModelPainter::Draw(const AppState& s, const CadModel& cad, float point_scale, int divisor) {
  const ScreenRect& v = s.view3d;
  // An unregistered site has no aligned map: no points, no frustums.
  if (s.db && frustums_shown_ != s.shown.index) UploadFrustums(*s.db, s.shown.index);
  UploadMarker(s);

  const glm::mat4 clip_from_cad = glm::mat4(s.camera.ClipFromCad(v));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  // Faces pushed back a little, so that their own edges win the depth test.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  mesh_program_->Use();
  mesh_program_->Set("u_clip_from_cad", clip_from_cad);
  // The light comes from over the viewer's shoulder, so that the facade facing the view is lit.
  const glm::dvec3 eye_dir = glm::normalize(s.camera.Eye() - s.camera.target());
  const glm::dvec3 up = Glm(cad.up_axis);
  mesh_program_->Set("u_light_dir_in_cad", glm::vec3(glm::normalize(eye_dir + 0.6 * up)));
  mesh_program_->Set("u_highlight_element", s.has_selection ? s.selection.element : -1);
  mesh_program_->Set(
      "u_highlight_color",
      glm::vec3(kHighlightRgb[0] / 255.0f, kHighlightRgb[1] / 255.0f, kHighlightRgb[2] / 255.0f));
  SetElementTextures(s);
  triangles_->Draw(GL_TRIANGLES);
  glDisable(GL_POLYGON_OFFSET_FILL);

  color_program_->Use();
  color_program_->Set("u_clip_from_cad", clip_from_cad);
  color_program_->Set("u_point_size", std::max(1.0f, 3.0f * point_scale));
  if (s.layers.edges) edges_->Draw(GL_LINES);
  glEnable(GL_PROGRAM_POINT_SIZE);
  // At a reduced resolution, as many points per pixel: a quarter of them at half resolution (the
  // first ones of the shuffled order, an even subsample still).
  if (s.layers.points)
    points_->Draw(
        GL_POINTS, 0,
        static_cast<GLsizei>(MapPointsDrawn(static_cast<std::size_t>(points_->vertex_count()),
                                            s.layers.point_budget) /
                             (divisor * divisor)));
  if (s.layers.frustums) frustums_->Draw(GL_LINES);
  // The snapped vertex is drawn through the model: it is a vertex of the surface, half hidden.
  glDisable(GL_DEPTH_TEST);
  glLineWidth(1.0f);
  marker_->Draw(GL_LINES, 0, 6);
  color_program_->Set("u_point_size", std::max(1.0f, 9.0f * point_scale));
  marker_->Draw(GL_POINTS, 6, 1);
  glDisable(GL_PROGRAM_POINT_SIZE);
}

}  // namespace plumbline::app
