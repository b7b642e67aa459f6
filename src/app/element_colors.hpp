// The model coloured by deviation on the GPU (issue 14 item 4): one RGBA texel per CAD element in
// a small texture (element e at texel (e % 1024, e / 1024), alpha 255 where the element takes the
// colour), which shaders/mesh.frag reads with texelFetch instead of the element type's colour. As
// the region mask (region_mask.hpp): a new inspection uploads four bytes per element, not a vertex
// array.
#pragma once

#include <epoxy/gl.h>

#include <cstdint>

#include "app_state.hpp"

namespace plumbline::app {

inline constexpr int kElementColorsWidth = 1024;

class ElementColors {
 public:
  ElementColors() = default;
  ~ElementColors();
  ElementColors(const ElementColors&) = delete;
  ElementColors& operator=(const ElementColors&) = delete;

  // Uploads the inspection's colours (none while the deviation layer is off), or with the states
  // layer the chosen flight's window states (flight_view.hpp), when they, the layers or the
  // project changed since the last call.
  void Sync(const AppState& state);
  // Binds the texture to texture unit `unit` (then makes unit 0 active again, as ImGui expects).
  void Bind(int unit) const;
  int element_count() const { return element_count_; }  // 0: nothing coloured

 private:
  GLuint texture_ = 0;
  int element_count_ = 0;
  int generation_ = -1;
  std::uint64_t revision_ = 0;
  bool shown_ = false;
  bool states_ = false;  // the chosen flight's window states, not the deviations
};

}  // namespace plumbline::app
