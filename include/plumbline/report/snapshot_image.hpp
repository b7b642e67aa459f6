// The snapshot PNG of a BCF viewpoint and the report's crop: the keyframe photo resampled into a
// SnapshotView (lens distortion removed, padding black), outlines drawn on it.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "plumbline/report/snapshot_camera.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct SnapshotOutline {
  std::vector<Eigen::Vector2d> points_px;  // snapshot pixels, a closed polygon
  std::array<std::uint8_t, 3> rgb{255, 48, 48};
  int thickness_px = 2;
};

struct SnapshotPngs {
  std::vector<std::uint8_t> snapshot;  // the whole view
  std::vector<std::uint8_t> crop;      // around the first outline (its box grown by half)
};

// Reads `photo` and renders it. Fails with a message naming the image when it cannot be read or
// its size is not the camera's.
Result<SnapshotPngs> RenderSnapshot(const std::filesystem::path& photo, const Camera& camera,
                                    const SnapshotView& view,
                                    const std::vector<SnapshotOutline>& outlines,
                                    int crop_max_side_px = 480);

// Width and height of a PNG from its IHDR chunk; (0, 0) when the bytes are not a PNG.
std::pair<int, int> PngSize(const std::vector<std::uint8_t>& png);

}  // namespace plumbline
