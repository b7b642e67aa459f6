#include "bcf_view.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

// BCF 2.1 allows 45-60 degrees, other tools write what they like: keep what a view can show.
constexpr double kMinFovDeg = 5, kMaxFovDeg = 120;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

bool IsBcfPath(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fs::is_regular_file(path / "bcf.version", ec);
  const std::string ext = Lower(path.extension().string());
  return ext == ".bcfzip";
}

CadViewPose CadViewFromBcf(const BcfPerspectiveCamera& camera,
                           const Eigen::Matrix3d& ifc_from_cad) {
  const Eigen::Matrix3d cad_from_ifc = ifc_from_cad.transpose();
  CadViewPose pose;
  pose.eye_in_cad = cad_from_ifc * camera.viewpoint;
  if (camera.direction.squaredNorm() > 1e-24)
    pose.forward_in_cad = (cad_from_ifc * camera.direction).normalized();
  if (camera.up.squaredNorm() > 1e-24) pose.up_in_cad = (cad_from_ifc * camera.up).normalized();
  const double fov_deg = std::clamp(camera.field_of_view_deg, kMinFovDeg, kMaxFovDeg);
  pose.fov_y_rad = fov_deg * M_PI / 180.0;
  return pose;
}

const BcfViewpoint* MainViewpoint(const BcfTopic& topic) {
  for (const BcfViewpoint& v : topic.viewpoints)
    if (v.camera) return &v;
  return topic.viewpoints.empty() ? nullptr : &topic.viewpoints.front();
}

BcfSelection FindBcfSelection(const CadModel& cad, const std::vector<std::string>& ifc_guids) {
  BcfSelection out;
  for (const std::string& guid : ifc_guids) {
    if (guid.empty()) continue;
    if (std::optional<std::size_t> e = cad.FindElement(guid)) {
      out.element = e;
      out.guid = guid;
      return out;
    }
  }
  return out;
}

}  // namespace plumbline::app
