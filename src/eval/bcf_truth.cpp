#include "plumbline/eval/bcf_truth.hpp"

#include <cmath>

#include "plumbline/cad/ifc_text.hpp"
#include "plumbline/report/snapshot_image.hpp"

namespace plumbline {
namespace {

const WindowInspection* ByGuid(const InspectionReport& inspection, const std::string& guid) {
  for (const WindowInspection& w : inspection.windows)
    if (w.guid == guid) return &w;
  return nullptr;
}

const SiteKeyframeTruth* TrueKeyframe(const Site& site, const std::string& image) {
  const std::string name = std::filesystem::path(image).filename().string();
  for (const SiteKeyframeTruth& k : site.keyframes)
    if (std::filesystem::path(k.image).filename() == name) return &k;
  return nullptr;
}

const SiteWindowTruth* TrueWindow(const Site& site, const std::string& element) {
  for (const SiteWindowTruth& w : site.windows)
    if (w.element == element) return &w;
  return nullptr;
}

}  // namespace

BcfCameraTruth CheckBcfAgainstTruth(const BcfArchive& archive, const InspectionReport& inspection,
                                    const SpatialDatabase& db, const Site& site,
                                    const SnapshotOptions& snapshot) {
  BcfCameraTruth out;
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(db.cad());
  double sum_sq = 0;
  for (const BcfTopic& t : archive.topics) {
    if (t.viewpoints.empty() || !t.viewpoints[0].camera || t.viewpoints[0].selection.empty()) {
      out.problems.push_back(t.title + ": no camera or selection");
      continue;
    }
    const BcfViewpoint& v = t.viewpoints[0];
    const WindowInspection* w = ByGuid(inspection, v.selection[0]);
    const SiteWindowTruth* truth = w ? TrueWindow(site, w->element) : nullptr;
    const SiteKeyframeTruth* keyframe = w ? TrueKeyframe(site, w->image) : nullptr;
    if (!truth || !keyframe) {
      out.problems.push_back(t.title + ": no ground truth for its window or keyframe");
      continue;
    }
    const SlamMap& map = db.project().map;
    const Keyframe* measured_in = map.FindKeyframe(w->keyframe);
    if (!measured_in) {
      out.problems.push_back(t.title + ": its keyframe is not in the map");
      continue;
    }
    const std::size_t k = measured_in - map.keyframes.data();
    const Result<SnapshotView> view = PlanSnapshot(db.CameraOf(k), snapshot);
    const auto [width, height] = PngSize(v.snapshot_png);
    if (!view || width != view->width || height != view->height) {
      out.problems.push_back(t.title + ": the snapshot is not the size its camera gives");
      continue;
    }
    ++out.topics;
    for (const Eigen::Vector3d& corner : truth->asbuilt_corners) {
      const auto got = ProjectThroughBcf(*v.camera, width, height, ifc_from_cad * corner);
      if (!got) {
        out.problems.push_back(t.title + ": a corner lies behind the BCF camera");
        continue;
      }
      const double e = (*got - view->Pixel(keyframe->cam_from_cad * corner)).norm();
      sum_sq += e * e;
      out.max_px = std::max(out.max_px, e);
      ++out.corners;
    }
  }
  if (out.corners > 0) out.rms_px = std::sqrt(sum_sq / out.corners);
  return out;
}

}  // namespace plumbline
