// Packs plane textures into one atlas (shelf packing, tallest first). Private to src/texture/.
#pragma once

#include <vector>

#include "plane_texture.hpp"

namespace plumbline::texture_detail {

// Charts keep their texel size; each is framed by padding/2 texels repeated from its edge.
// Errors: an atlas side over options.max_atlas_px (asks for a coarser texel size).
Result<TexturedModel> PackAtlas(const std::vector<TexturePlane>& planes,
                                const std::vector<PlaneTexture>& textures,
                                const TextureOptions& options);

}  // namespace plumbline::texture_detail
