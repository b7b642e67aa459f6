// plumbline info: what is in a file someone sent you — a CAD model, a SLAM map or a site folder.
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "json_out.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/slam/map_io.hpp"

namespace plumbline::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Box(const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) return nullptr;
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}},
          {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

json CadInfo(const CadModel& m) {
  json by_type = json::object();
  for (const auto& [type, count] : m.CountByType()) by_type[type] = count;
  return {{"kind", "cad_model"},
          {"file", m.source},
          {"elements", m.elements.size()},
          {"elements_by_type", by_type},
          {"triangles", m.TriangleCount()},
          {"bounding_box_m", Box(m.Bounds())},
          {"up_axis", {m.up_axis.x(), m.up_axis.y(), m.up_axis.z()}},
          {"up_axis_source", m.up_axis_source},
          {"metres_per_unit", m.metres_per_unit}};
}

json MapInfo(const SlamMap& map, const std::string& file) {
  json cams = json::array();
  for (const Camera& c : map.cameras)
    cams.push_back({{"id", c.id},
                    {"width", c.width},
                    {"height", c.height},
                    {"fx", c.fx},
                    {"fy", c.fy},
                    {"cx", c.cx},
                    {"cy", c.cy},
                    {"k1", c.k1},
                    {"k2", c.k2},
                    {"p1", c.p1},
                    {"p2", c.p2},
                    {"k3", c.k3}});
  return {{"kind", "slam_map"},
          {"file", file},
          {"keyframes", map.keyframes.size()},
          {"points", map.points.size()},
          {"observations", map.ObservationCount()},
          {"mean_track_length", map.MeanTrackLength()},
          {"mean_observations_per_keyframe",
           map.keyframes.empty() ? 0.0 : double(map.ObservationCount()) / map.keyframes.size()},
          {"cameras", cams}};
}

bool LooksLikeMap(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec))
    return fs::exists(p / "cameras.txt", ec) || fs::exists(p / "cameras.bin", ec);
  const std::string ext = p.extension().string();
  if (ext == ".msg" || ext == ".msgpack") return true;
  if (ext == ".json") {  // a native map names its format; anything else JSON is not a CAD model
    std::ifstream in(p);
    std::string head(256, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    return head.find("plumbline-map") != std::string::npos;
  }
  return false;
}

// The chosen flight, as info prints it.
json FlightJson(const ProjectFlight& f) {
  return {{"id", f.flight_id}, {"date", f.date}, {"keyframes", f.map.keyframes.size()}};
}

}  // namespace

int RunInfo(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--flight"}, {"--help"}, &args); !e.empty())
    return Fail("info", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout << "usage: plumbline info FILE_OR_SITE [--flight DATE|N]\n"
                 "  a project (its flights, and the chosen flight's map and registration: the\n"
                 "  latest unless --flight names one),\n"
                 "  a CAD model (IFC, FBX, OBJ, DAE, glTF/GLB, PLY), a SLAM map (COLMAP folder,\n"
                 "  stella_vslam .msg, plumbline .json) or a site folder (with site.json)\n";
    return args.Has("--help") ? 0 : 1;
  }
  const fs::path path = args.positional[0];
  std::error_code ec;
  if (!fs::exists(path, ec)) return Fail("info", path.string() + ": no such file or folder");
  json out;
  if (path.extension() == ".plumbline") {
    auto project = LoadProject(path);
    if (!project) return Fail("info", project.error().message);
    if (Status chosen = SelectFlight(*project, args.Get("--flight").value_or("")); !chosen)
      return Fail("info", path.string() + ": " + chosen.error().message);
    out = {{"kind", "project"},
           {"file", path.string()},
           {"schema_version", project->schema_version},
           {"site_dir", project->site_dir},
           {"cad_model", project->cad_model},
           {"images_dir", project->images_dir},
           {"map_source", project->map_source},
           {"missing_inputs", MissingJson(*project, path)},
           {"registered", project->registered},
           {"planes", project->planes.size()},
           {"map", MapInfo(project->map, path.string())}};
    if (!project->keyframe_checks.empty()) {
      std::map<std::string, int> counts = {
          {"agrees", 0}, {"undecided", 0}, {"excluded", 0}, {"relocalised", 0}};
      for (const KeyframeCheck& c : project->keyframe_checks) ++counts[c.state];
      out["keyframe_check"] = counts;
      // The ones to click in with `plumbline place`.
      nlohmann::json excluded = nlohmann::json::array();
      for (std::size_t k = 0;
           k < project->keyframe_checks.size() && k < project->map.keyframes.size(); ++k)
        if (project->keyframe_checks[k].state == "excluded")
          excluded.push_back({{"keyframe", project->keyframe_checks[k].keyframe_id},
                              {"image", project->map.keyframes[k].image},
                              {"reason", project->keyframe_checks[k].reason}});
      out["keyframe_check"]["excluded_keyframes"] = excluded;
    }
    if (project->registered) {
      out["method"] = project->registration.method;
      out["cad_from_map"] = SimJson(project->registration.cad_from_map);
    }
    out["flight"] = FlightJson(*project);
    out["flights"] = json::array();
    for (const FlightSummary& f : ListFlights(*project))
      out["flights"].push_back({{"id", f.flight_id},
                                {"date", f.date},
                                {"keyframes", f.keyframes},
                                {"registered", f.registered}});
  } else if (fs::is_directory(path, ec) && fs::exists(path / "site.json", ec)) {
    auto site = LoadSite(path);
    if (!site) return Fail("info", site.error().message);
    auto cad = LoadCadModel(site->cad_model);
    if (!cad) return Fail("info", cad.error().message);
    auto map = ReadSlamMap(site->map_colmap);
    if (!map) return Fail("info", map.error().message);
    out = {{"kind", "site"},
           {"folder", path.string()},
           {"name", site->config.name},
           {"seed", site->config.seed},
           {"has_ground_truth", site->has_ground_truth},
           {"windows", site->windows.size()},
           {"cad_model", CadInfo(*cad)},
           {"map", MapInfo(*map, site->map_colmap.string())}};
    if (site->has_ground_truth) out["cad_from_map_scale"] = site->cad_from_map.scale;
  } else if (LooksLikeMap(path)) {
    auto map = ReadSlamMap(path);
    if (!map) return Fail("info", map.error().message);
    out = MapInfo(*map, path.string());
  } else if (fs::is_directory(path, ec)) {
    return Fail("info", path.string() +
                            ": a folder that is neither a site (site.json) nor a COLMAP model "
                            "(cameras.txt / cameras.bin)");
  } else {
    auto cad = LoadCadModel(path);
    if (!cad) return Fail("info", cad.error().message);
    out = CadInfo(*cad);
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
