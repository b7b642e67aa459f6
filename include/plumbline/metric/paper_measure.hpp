// The paper's measurement (section 5.5): the scale factor is the CAD height of the window nearest
// the clicks divided by that window's detected pixel height; the distance is the clicks' pixel
// distance times that scale.
#pragma once

#include "plumbline/image/gray_image.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/window_detector.hpp"

namespace plumbline {

// `image` is keyframe `keyframe_index`'s image. Fails when no window is detected, or when the
// nearest detected window is not a window element of the model.
Measurement MeasurePaper(const SpatialDatabase& db, std::size_t keyframe_index,
                         const GrayImage& image, const Eigen::Vector2d& from_px,
                         const Eigen::Vector2d& to_px, const MeasureOptions& options = {},
                         const WindowDetectorOptions& detector = {});

}  // namespace plumbline
