// Writes a TexturedModel as glTF 2.0 binary (.glb: the atlas embedded as PNG) or as Wavefront
// OBJ + MTL + PNG. Both put one mesh per plane (named "plane_<index into ProjectData::planes>"),
// one material with the atlas as its base-colour / diffuse texture, CAD-frame metres (+Y up, as
// glTF).
#pragma once

#include <filesystem>

#include "plumbline/texture/texture.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// By extension: ".glb", or ".obj" (also writes <stem>.mtl and <stem>.png beside it). Every file is
// written to a temporary name and renamed into place, so a failure leaves nothing half-written.
// Errors name the file: an unknown extension, a folder that cannot be written, PNG encoding.
Status WriteTexturedModel(const TexturedModel& model, const std::filesystem::path& file);
Status WriteGlb(const TexturedModel& model, const std::filesystem::path& file);
Status WriteObj(const TexturedModel& model, const std::filesystem::path& file);

// The atlas as PNG bytes.
Result<std::vector<std::uint8_t>> EncodeAtlasPng(const TexturedModel& model);

}  // namespace plumbline
