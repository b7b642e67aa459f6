#include "plumbline/inputs/project_inputs.hpp"

#include <algorithm>
#include <cstdio>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/image/image_size.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/slam/map_parts.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

bool IsFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

std::string CadFingerprint(const CadModel& model) {
  std::vector<std::string> names;
  names.reserve(model.elements.size());
  for (const CadElement& e : model.elements) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (const std::string& n : names) {
    for (unsigned char c : n) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0x0A) * 1099511628211ull;  // a separator, so that {"ab","c"} differs from {"a","bc"}
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::to_string(model.elements.size()) + " elements, names " + hex;
}

Result<MapInput> ReadMapInput(const fs::path& path) {
  MapInput in;
  in.source = path;
  const fs::path index = path / "map.json";
  if (IsFolder(path) && Exists(index)) {
    auto text = ReadFileBytes(index);
    if (!text) return text.error();
    const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || j.value("format", "") != "plumbline-colmap-maps")
      return Error{index.string() +
                   ": not a plumbline map index (format is not plumbline-colmap-maps)"};
    const auto& models = j.value("models", nlohmann::json::array());
    if (!models.is_array() || models.empty() || !models[0].is_object() ||
        !models[0].contains("folder") || !models[0]["folder"].is_string())
      return Error{index.string() + ": lists no reconstructed model"};
    // Every model is kept, in one map (map_parts.hpp): the clicks register the part they are in;
    // the others are checked against the model, re-localised, or placed by clicks of their own.
    std::vector<SlamMap> maps;
    std::string sizes;
    for (const auto& m : models) {
      if (!m.is_object() || !m.contains("folder") || !m["folder"].is_string())
        return Error{index.string() + ": a model entry without its folder"};
      auto model = ReadSlamMap(path / m["folder"].get<std::string>());
      if (!model) return model.error();
      sizes += (sizes.empty() ? "" : ", ") + std::to_string(model->keyframes.size());
      maps.push_back(std::move(*model));
    }
    const std::string left_note = [&] {
      const auto& left = j.value("images_left_out", nlohmann::json::array());
      return left.is_array() && !left.empty()
                 ? std::to_string(left.size()) + " images are in no reconstructed model"
                 : "";
    }();
    if (!left_note.empty()) in.notes.push_back(left_note);
    if (maps.size() > 1) {
      in.notes.push_back(
          "the reconstruction split into " + std::to_string(maps.size()) + " models (" + sizes +
          " images), all kept: the clicks register the one they are in; each other is re-localised "
          "against the model or placed by clicks of its own (plumbline place)");
      auto merged = MergeMaps(maps);
      if (!merged) return Error{index.string() + ": " + merged.error().message};
      in.map = std::move(*merged);
    } else {
      in.map = std::move(maps.front());
      in.source = path / models[0]["folder"].get<std::string>();
    }
    SortKeyframesByCaptureOrder(in.map);
    return in;
  }
  auto map = ReadSlamMap(in.source);
  if (!map) return map.error();
  in.map = std::move(*map);
  // An engineer's map comes in its writer's order (COLMAP: extraction order): capture order
  // is what "the keyframe after" and the source keyframe of a point mean.
  SortKeyframesByCaptureOrder(in.map);
  return in;
}

Status CheckImagesAgainstMap(const SlamMap& map, const fs::path& images_dir,
                             const InputCheckOptions& o) {
  if (Status s = o.Check(); !s) return s;
  if (!Exists(images_dir)) return Error{images_dir.string() + ": images folder not found"};
  if (!IsFolder(images_dir))
    return Error{images_dir.string() + ": is a file, expected the folder of images"};
  std::vector<std::string> missing;
  const int total = static_cast<int>(map.keyframes.size());
  for (int k = 0; k < total; ++k) {
    const Keyframe& kf = map.keyframes[k];
    if (kf.image.empty())
      return Error{"keyframe " + std::to_string(kf.id) +
                   " names no image: the map cannot be matched to photos"};
    if (!Exists(images_dir / kf.image)) missing.push_back(kf.image);
  }
  if (!missing.empty()) {
    std::string names;
    for (std::size_t i = 0; i < missing.size() && static_cast<int>(i) < o.list_missing; ++i)
      names += (i ? ", " : "") + missing[i];
    return Error{images_dir.string() + ": " + std::to_string(missing.size()) + " of the map's " +
                 std::to_string(total) + " keyframe images are missing: " + names +
                 (static_cast<int>(missing.size()) > o.list_missing ? ", ..." : "")};
  }
  for (int k = 0; k < total; ++k) {
    const Keyframe& kf = map.keyframes[k];
    const Camera* cam = map.FindCamera(kf.camera_id);
    if (!cam)
      return Error{"keyframe " + std::to_string(kf.id) + " names camera " +
                   std::to_string(kf.camera_id) + ", which the map lacks"};
    const Result<Eigen::Vector2i> size = ReadImageSize(images_dir / kf.image);
    if (!size) return size.error();
    if (size->x() != cam->width || size->y() != cam->height)
      return Error{(images_dir / kf.image).string() + ": image is " + std::to_string(size->x()) +
                   "x" + std::to_string(size->y()) + " but the map's camera " +
                   std::to_string(cam->id) + " is " + std::to_string(cam->width) + "x" +
                   std::to_string(cam->height) +
                   " (images resized after mapping, or the wrong folder?)"};
    if (o.progress) o.progress(k + 1, total);
  }
  return Ok{};
}

Status CheckMapUsable(const SlamMap& map, const fs::path& source) {
  std::unordered_set<std::int64_t> observed;
  for (const MapPoint& p : map.points)
    for (const Observation& ob : p.observations) observed.insert(ob.keyframe_id);
  int with_points = 0;
  for (const Keyframe& k : map.keyframes) with_points += observed.count(k.id) ? 1 : 0;
  if (map.keyframes.size() < 2)
    return Error{source.string() + ": the map has " + std::to_string(map.keyframes.size()) +
                 " keyframe(s); registration needs at least two"};
  if (map.points.empty()) return Error{source.string() + ": the map has no points"};
  if (with_points < 2)
    return Error{source.string() + ": only " + std::to_string(with_points) +
                 " keyframe(s) observe map points; registration needs two"};
  return Ok{};
}

Result<NewProjectReport> MakeNewProject(const ProjectInputs& in, const fs::path& project_file,
                                        const InputCheckOptions& o) {
  if (Status s = o.Check(); !s) return s.error();
  if (in.model.empty()) return Error{"no CAD model given"};
  if (in.images_dir.empty()) return Error{"no images folder given"};
  if (in.map.empty()) return Error{"no map given"};
  Result<CadModel> cad = LoadCadModel(in.model);
  if (!cad) return cad.error();
  std::size_t with_triangles = 0;
  for (const CadElement& e : cad->elements) with_triangles += e.triangles.empty() ? 0 : 1;
  if (with_triangles == 0)
    return Error{in.model.string() + ": the model has no elements with geometry"};
  Result<MapInput> map = ReadMapInput(in.map);
  if (!map) return map.error();
  if (Status s = CheckMapUsable(map->map, map->source); !s) return s.error();
  if (Status s = CheckImagesAgainstMap(map->map, in.images_dir, o); !s) return s.error();

  NewProjectReport r;
  r.cad_elements = cad->elements.size();
  r.cad_triangles = cad->TriangleCount();
  r.images_checked = static_cast<int>(map->map.keyframes.size());
  r.notes = map->notes;
  ProjectData& p = r.project;
  p.cad_model = PortableInputPath(in.model, project_file);
  p.images_dir = PortableInputPath(in.images_dir, project_file);
  p.map_source = PortableInputPath(map->source, project_file);
  p.cad_fingerprint = CadFingerprint(*cad);
  p.map = std::move(map->map);
  p.registered = false;
  return r;
}

std::vector<MissingInput> MissingInputs(const ProjectData& p, const fs::path& project_file) {
  std::vector<MissingInput> missing;
  const fs::path model = ResolveInputPath(p.cad_model, project_file);
  const fs::path images = ResolveInputPath(p.images_dir, project_file);
  if (model.empty() || !Exists(model)) missing.push_back({"model", model.string()});
  if (images.empty() || !IsFolder(images)) missing.push_back({"images", images.string()});
  return missing;
}

Result<std::vector<std::string>> RelinkProject(ProjectData& project, const fs::path& project_file,
                                               const RelinkInputs& in, const InputCheckOptions& o) {
  if (Status s = o.Check(); !s) return s.error();
  if (in.model.empty() && in.images_dir.empty())
    return Error{"nothing to relink: give --model FILE and/or --images DIR"};
  std::vector<std::string> done;
  std::string fingerprint = project.cad_fingerprint;
  if (!in.model.empty()) {
    Result<CadModel> cad = LoadCadModel(in.model);
    if (!cad) return cad.error();
    const std::string found = CadFingerprint(*cad);
    if (!project.cad_fingerprint.empty() && found != project.cad_fingerprint)
      return Error{in.model.string() + ": not the project's model (it has " + found +
                   "; the project's had " + project.cad_fingerprint + ")"};
    done.push_back("model -> " + in.model.string() +
                   (project.cad_fingerprint.empty()
                        ? " (the project predates model fingerprints: not checked)"
                        : " (same " + found + ")"));
    fingerprint = found;
  }
  if (!in.images_dir.empty()) {
    if (Status s = CheckImagesAgainstMap(project.map, in.images_dir, o); !s) return s.error();
    done.push_back("images -> " + in.images_dir.string() + " (" +
                   std::to_string(project.map.keyframes.size()) +
                   " keyframe images, sizes match the cameras)");
  }
  if (!in.model.empty()) project.cad_model = PortableInputPath(in.model, project_file);
  if (!in.images_dir.empty()) project.images_dir = PortableInputPath(in.images_dir, project_file);
  project.cad_fingerprint = fingerprint;
  return done;
}

}  // namespace plumbline
