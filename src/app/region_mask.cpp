#include "region_mask.hpp"

#include <algorithm>
#include <vector>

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
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kRegionMaskWidth, rows, 0, GL_RED, GL_UNSIGNED_BYTE,
               mask.data());
  // No mip-maps: texelFetch of level 0 needs a complete texture, which NEAREST without mips is.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

void RegionMask::Bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace plumbline::app
