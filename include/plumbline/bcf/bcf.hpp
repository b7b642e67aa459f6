// BCF (BIM Collaboration Format) topics as plumbline writes and reads them: BCF-XML 2.1 and 3.0
// (buildingSMART; the schemas are in ../shared/data/bcf, shared/FORMATS.md). A .bcfzip holds
// bcf.version and one folder per topic, named by the topic's GUID, with markup.bcf, one .bcfv per
// viewpoint and its snapshot PNG. Coordinates are the IFC file's world frame (Z up) in metres,
// angles in degrees. Pure format code: no geometry beyond the numbers it carries.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/util/result.hpp"

namespace plumbline {

enum class BcfVersion { k2_1, k3_0 };
// "2.1" / "3.0".
const char* BcfVersionName(BcfVersion version);
Result<BcfVersion> ParseBcfVersion(const std::string& text);

struct BcfPerspectiveCamera {
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // camera centre, IFC world, metres
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Vertical field of view, degrees (plumbline writes the vertical angle in 2.1 too, as Solibri
  // reads it; the 2.1 schema allows only 45-60).
  double field_of_view_deg = 60;
  double aspect_ratio = 0;  // width / height; written in 3.0 only (0 = not known, read from 2.1)
};

struct BcfViewpoint {
  std::string guid;                        // lower-case UUID
  std::string file = "viewpoint.bcfv";     // the .bcfv file name in the topic folder
  std::string snapshot_file;               // "snapshot.png", or empty
  std::vector<std::uint8_t> snapshot_png;  // the PNG's bytes (written when not empty)
  std::vector<std::string> selection;      // IfcGuids of the selected components
  bool default_visibility = true;
  std::optional<BcfPerspectiveCamera> camera;
};

struct BcfTopic {
  std::string guid;  // lower-case UUID, also the folder name
  std::string title, description;
  std::string topic_type = "Issue", topic_status = "Open";
  std::string creation_date;  // xs:dateTime, e.g. "2026-12-22T10:00:00Z"
  std::string creation_author;
  std::vector<std::string> labels;
  std::string ifc_file;     // Header/File/Filename, or empty
  std::string ifc_project;  // Header/File@IfcProject (a GlobalId), or empty
  std::vector<BcfViewpoint> viewpoints;
};

struct BcfArchive {
  BcfVersion version = BcfVersion::k2_1;
  std::vector<BcfTopic> topics;
};

// The XML of each file, as the schemas order and name its elements.
std::string VersionXml(BcfVersion version);
std::string MarkupXml(const BcfTopic& topic, BcfVersion version);
std::string ViewpointXml(const BcfViewpoint& viewpoint, BcfVersion version);

// Writes `archive` to `path` (a .bcfzip): to a temporary name beside it, renamed over `path` only
// when complete, so a failure never leaves a half-written file. Fails with a message naming the
// file when it cannot be written, or when a topic is not writable (no GUID, a 2.1 field of view
// outside 45-60 degrees, an IfcGuid that is not 22 characters).
Status WriteBcfZip(const BcfArchive& archive, const std::filesystem::path& path);

// Reads a .bcfzip, or a folder holding bcf.version and topic folders (an unzipped archive). The
// viewpoint files are those the markup lists (any names); snapshots are read into snapshot_png.
Result<BcfArchive> ReadBcf(const std::filesystem::path& path);

// The archive's files as stored (path inside the archive -> bytes), for validation and tools.
Result<std::map<std::string, std::string>> ReadBcfEntries(const std::filesystem::path& path);

}  // namespace plumbline
