// Draws the 3D view: the CAD model (shaded, element edges, the selected element highlighted), the
// aligned map points, the keyframe frustums and the snapped-vertex marker, into the view's
// rectangle of the window.
#pragma once

#include <filesystem>
#include <memory>

#include "app_state.hpp"
#include "element_colors.hpp"
#include "gl_mesh.hpp"
#include "gl_program.hpp"
#include "model_mesh.hpp"
#include "offscreen_target.hpp"
#include "region_mask.hpp"

namespace plumbline::app {

class ModelPainter {
 public:
  // Compiles shaders/mesh.* and shaders/color.*; errors name the file.
  Status Setup(const std::filesystem::path& shader_dir);
  // A new project: its model, points and frustums; without a database (a site being registered)
  // the model alone.
  void Upload(const ModelMesh& mesh, const SpatialDatabase* db);
  // framebuffer_scale: framebuffer pixels per screen pixel (HiDPI). Returns the divisor of the
  // resolution the view was drawn at (1: full).
  int Render(const AppState& state, int framebuffer_height, float framebuffer_scale);

 private:
  void UploadFrustums(const SpatialDatabase& db, int shown_index);
  void UploadMarker(const AppState& state);
  // The per-element textures mesh.frag reads (the region's tint, the deviation colours), bound
  // to units 1 and 2 with their uniforms; the mesh program in use.
  void SetElementTextures(const AppState& state);
  // The model, edges, points, frustums and marker into the bound target (the viewport set), at
  // 1/divisor of the view's resolution.
  void Draw(const AppState& state, const CadModel& cad, float point_scale, int divisor);

  std::unique_ptr<GlProgram> mesh_program_, color_program_;
  std::unique_ptr<GlMesh> triangles_, edges_, points_, frustums_, marker_;
  int frustums_shown_ = -2;  // the shown keyframe the frustums were coloured for
  double frustum_depth_m_ = 1;
  bool uploaded_ = false;
  RegionMask region_mask_;        // the inspection region's tint
  ElementColors element_colors_;  // the windows' deviation colours after Inspect all
  OffscreenTarget reduced_;       // the view at reduced resolution while its camera moves
};

}  // namespace plumbline::app
