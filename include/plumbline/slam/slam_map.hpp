// The keyframe SLAM map: keyframes with poses and map points with their source keyframes.
//
// World frame: whatever the SLAM system used (typically keyframe 0's camera at identity, arbitrary
// scale). Poses are cam_from_world (plumbline/geometry/rigid3.hpp). Observation pixels are in the
// original (distorted) image, OpenCV pixel-centre convention (plumbline/geometry/camera.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"

namespace plumbline {

struct Keyframe {
  std::int64_t id = 0;
  std::string image;  // image file name or path relative to the map's image folder; may be empty
  double timestamp = 0.0;  // seconds
  int camera_id = 0;
  Rigid3d cam_from_world;
};

struct Observation {
  std::int64_t keyframe_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // distorted image pixel
};

struct MapPoint {
  std::int64_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world (map) frame
  // The keyframe that first observed the point: the paper's "source keyframe" (section 5.4).
  std::int64_t reference_keyframe = -1;
  std::vector<Observation> observations;
  Eigen::Matrix<std::uint8_t, 3, 1> color = Eigen::Matrix<std::uint8_t, 3, 1>::Zero();
};

struct SlamMap {
  std::vector<Camera> cameras;
  std::vector<Keyframe> keyframes;  // in capture order
  std::vector<MapPoint> points;

  const Camera* FindCamera(int id) const;
  const Keyframe* FindKeyframe(std::int64_t id) const;
  // Mean number of observations per map point (0 for an empty map).
  double MeanTrackLength() const;
  std::size_t ObservationCount() const;
};

// File names in capture order: digit runs compare as numbers ("frame_9" < "frame_10").
bool NaturalNameLess(const std::string& a, const std::string& b);

// Puts the keyframes in capture order, taken from their image names (drone photos and video
// frames are named in capture order; COLMAP numbers images in the order it extracted them, which
// is not: shared/BUILD-NOTES.md), and makes each point's reference keyframe its earliest observer
// in that order. Ids are kept. Does nothing, and returns false, when some keyframe has no name.
bool SortKeyframesByCaptureOrder(SlamMap& map);

}  // namespace plumbline
