// Issue 14's check that an exported BCF camera is the photo's camera: each topic's window's true
// as-built corners (the site's ground truth, CAD frame, taken to IFC coordinates) projected
// through the BCF PerspectiveCamera alone (position, direction, up, vertical field of view, the
// snapshot's size) against where the keyframe's true pose puts them in the undistorted snapshot.
#pragma once

#include <string>
#include <vector>

#include "plumbline/bcf/bcf.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/report/snapshot_camera.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

struct BcfCameraTruth {
  int topics = 0, corners = 0;
  double rms_px = 0, max_px = 0;
  std::vector<std::string> problems;  // topics that could not be checked, and why
};

// `archive` as read back from the written file; `inspection` the one it was made from (for each
// topic's keyframe); `snapshot` the options it was written with.
BcfCameraTruth CheckBcfAgainstTruth(const BcfArchive& archive, const InspectionReport& inspection,
                                    const SpatialDatabase& db, const Site& site,
                                    const SnapshotOptions& snapshot);

}  // namespace plumbline
