#include "region_mask.hpp"

#include <algorithm>
#include <vector>

#include "element_texture.hpp"

namespace plumbline::app {

RegionMask::~RegionMask() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void RegionMask::Sync(const AppState& s) {
  if (texture_ && generation_ == s.db_generation && revision_ == s.region.revision()) return;
  if (!texture_) glGenTextures(1, &texture_);
  generation_ = s.db_generation;
  revision_ = s.region.revision();
  element_count_ = s.db ? static_cast<int>(s.db->cad().elements.size()) : 0;
  const int rows = std::max(1, (element_count_ + kRegionMaskWidth - 1) / kRegionMaskWidth);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(rows) * kRegionMaskWidth, 0);
  for (int e : s.region.elements())
    if (e >= 0 && e < element_count_) mask[e] = 255;
  UploadElementTexture(texture_, GL_R8, GL_RED, kRegionMaskWidth, rows, mask.data());
}

void RegionMask::Bind(int unit) const { BindElementTexture(texture_, unit); }

}  // namespace plumbline::app
