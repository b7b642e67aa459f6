// The inspection region on the GPU: one byte per CAD element in a small R8 texture (element e at
// texel (e % 1024, e / 1024)), which shaders/mesh.frag reads with texelFetch to tint the region's
// elements. A texture rather than a vertex attribute, so that a change of the region uploads one
// byte per element, not one per vertex.
#pragma once

#include <epoxy/gl.h>

#include <cstdint>

#include "app_state.hpp"

namespace plumbline::app {

// Tint of region elements (shaders/mesh.frag mixes it over the shaded colour).
inline constexpr float kRegionTintRgb[3] = {0.05f, 0.80f, 0.60f};
inline constexpr int kRegionMaskWidth = 1024;

class RegionMask {
 public:
  RegionMask() = default;
  ~RegionMask();
  RegionMask(const RegionMask&) = delete;
  RegionMask& operator=(const RegionMask&) = delete;

  // Uploads the region when it, or the project, changed since the last call.
  void Sync(const AppState& state);
  // Binds the mask to texture unit `unit` (then makes unit 0 active again, as ImGui expects).
  void Bind(int unit) const;
  int element_count() const { return element_count_; }

 private:
  GLuint texture_ = 0;
  int element_count_ = 0;
  int generation_ = -1;
  std::uint64_t revision_ = 0;
};

}  // namespace plumbline::app
