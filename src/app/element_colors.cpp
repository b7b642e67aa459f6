#include "element_colors.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "element_texture.hpp"

namespace plumbline::app {
namespace {

std::uint8_t Byte(float v) {
  return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)));
}

}  // namespace

ElementColors::~ElementColors() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void ElementColors::Sync(const AppState& s) {
  // The states layer, once the states are computed, shows over the deviation layer.
  const bool states = s.db && s.layers.states && !s.flights.colouring.empty();
  const bool shown = states || (s.db && s.inspect.report && s.layers.deviation);
  const std::uint64_t revision = states ? s.flights.revision : s.inspect.revision;
  if (texture_ && generation_ == s.db_generation && revision_ == revision && shown_ == shown &&
      states_ == states)
    return;
  if (!texture_) glGenTextures(1, &texture_);
  generation_ = s.db_generation;
  revision_ = revision;
  shown_ = shown;
  states_ = states;
  element_count_ = shown ? static_cast<int>(s.db->cad().elements.size()) : 0;
  const int rows = std::max(1, (element_count_ + kElementColorsWidth - 1) / kElementColorsWidth);
  std::vector<std::uint8_t> rgba(4 * static_cast<std::size_t>(rows) * kElementColorsWidth, 0);
  if (shown) {
    for (const WindowColour& w : states ? s.flights.colouring : s.inspect.colouring.windows) {
      if (w.element < 0 || w.element >= element_count_) continue;
      std::uint8_t* texel = &rgba[4 * static_cast<std::size_t>(w.element)];
      for (int i = 0; i < 3; ++i) texel[i] = Byte(w.rgb[i]);
      texel[3] = 255;
    }
  }
  UploadElementTexture(texture_, GL_RGBA8, GL_RGBA, kElementColorsWidth, rows, rgba.data());
}

void ElementColors::Bind(int unit) const { BindElementTexture(texture_, unit); }

}  // namespace plumbline::app
