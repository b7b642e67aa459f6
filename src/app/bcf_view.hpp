// Reading BCF back in the window (issue 14 item 2): which paths open as BCF, and a topic's
// viewpoint turned into what the 3D view shows. BCF cameras are in the IFC file's world frame
// (Z up, metres); the view works in plumbline's CAD frame, and ifc_from_cad (IfcFromCad,
// cad/ifc_text.hpp) is a rotation, so its transpose takes a BCF camera into the CAD frame.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/bcf/bcf.hpp"
#include "plumbline/cad/cad_model.hpp"

namespace plumbline::app {

// A .bcfzip file, or a folder holding bcf.version (an unzipped archive, as the
// buildingSMART examples are); anything else opens as a project.
bool IsBcfPath(const std::filesystem::path& path);

// A BCF perspective camera in the CAD frame: the eye, unit forward and up, the vertical field of
// view (radians).
struct CadViewPose {
  Eigen::Vector3d eye_in_cad = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward_in_cad = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up_in_cad = Eigen::Vector3d::UnitY();
  double fov_y_rad = 0.7854;
};
CadViewPose CadViewFromBcf(const BcfPerspectiveCamera& camera, const Eigen::Matrix3d& ifc_from_cad);

// The first viewpoint of `topic` that has a camera, else its first viewpoint, else nullptr.
const BcfViewpoint* MainViewpoint(const BcfTopic& topic);

// The first of `ifc_guids` the model has (CadModel::FindElement), and which one it was.
struct BcfSelection {
  std::optional<std::size_t> element;
  std::string guid;  // the IfcGuid that found it; empty when none did
};
BcfSelection FindBcfSelection(const CadModel& cad, const std::vector<std::string>& ifc_guids);

}  // namespace plumbline::app
