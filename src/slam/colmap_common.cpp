// The parts of COLMAP model I/O that the text and the binary formats share (colmap_common.hpp):
// the camera model table, linking the raw tables into a SlamMap, and the writers' checks.
#include "colmap_common.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "plumbline/util/files.hpp"

namespace plumbline::colmap_io {

namespace fs = std::filesystem;
using slam_io::FormatError;

std::string FormatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// ---------------------------------------------------------------------------------------------
// Camera models

namespace {

// Ids as in COLMAP's sensor/models.h; the unsupported ones are listed to name them in errors.
constexpr ColmapModel kModels[] = {{0, "SIMPLE_PINHOLE", 3, true},
                                   {1, "PINHOLE", 4, true},
                                   {2, "SIMPLE_RADIAL", 4, true},
                                   {3, "RADIAL", 5, true},
                                   {4, "OPENCV", 8, true},
                                   {5, "OPENCV_FISHEYE", 8, false},
                                   {6, "FULL_OPENCV", 12, true},
                                   {7, "FOV", 5, false},
                                   {8, "SIMPLE_RADIAL_FISHEYE", 4, false},
                                   {9, "RADIAL_FISHEYE", 5, false},
                                   {10, "THIN_PRISM_FISHEYE", 12, false}};
constexpr int kPinhole = 1, kOpenCv = 4, kFullOpenCv = 6;

}  // namespace

const ColmapModel* FindModel(std::string_view name) {
  for (const ColmapModel& m : kModels)
    if (name == m.name) return &m;
  return nullptr;
}
const ColmapModel* FindModel(int id) {
  for (const ColmapModel& m : kModels)
    if (id == m.id) return &m;
  return nullptr;
}
const char* SupportedModelsHint() {
  return " (supported: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, FULL_OPENCV with "
         "k4 = k5 = k6 = 0)";
}
// Models with one focal length list f cx cy ..., the others fx fy cx cy ...
int PrincipalPointIndex(const ColmapModel& m) {
  return m.id == 0 || m.id == 2 || m.id == 3 ? 1 : 2;
}

std::string CameraFromParams(const ColmapModel& m, int id, std::int64_t width, std::int64_t height,
                             const std::vector<double>& p, Camera& cam) {
  cam = Camera{};
  cam.id = id;
  cam.width = static_cast<int>(width);
  cam.height = static_cast<int>(height);
  if (PrincipalPointIndex(m) == 1) {
    cam.fx = cam.fy = p[0];
    cam.cx = p[1];
    cam.cy = p[2];
    if (m.num_params >= 4) cam.k1 = p[3];
    if (m.num_params >= 5) cam.k2 = p[4];
  } else {
    cam.fx = p[0];
    cam.fy = p[1];
    cam.cx = p[2];
    cam.cy = p[3];
    if (m.num_params >= 8) {
      cam.k1 = p[4];
      cam.k2 = p[5];
      cam.p1 = p[6];
      cam.p2 = p[7];
    }
    if (m.num_params == 12) {
      cam.k3 = p[8];
      if (p[9] != 0 || p[10] != 0 || p[11] != 0)
        return "camera " + std::to_string(id) +
               ": FULL_OPENCV with rational distortion (k4, k5, k6 = " + FormatDouble(p[9]) + ", " +
               FormatDouble(p[10]) + ", " + FormatDouble(p[11]) +
               ") is unsupported; only k4 = k5 = k6 = 0 matches plumbline's camera model";
    }
  }
  const std::string why = cam.Validate();
  return why.empty() ? std::string() : "camera " + std::to_string(id) + ": " + why;
}

std::pair<int, std::vector<double>> ParamsFromCamera(const Camera& c) {
  if (!c.HasDistortion()) return {kPinhole, {c.fx, c.fy, c.cx, c.cy}};
  if (c.k3 == 0) return {kOpenCv, {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2}};
  return {kFullOpenCv, {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3, 0, 0, 0}};
}

// ---------------------------------------------------------------------------------------------
// Reading

void Locator::Fail(std::size_t loc, const std::string& what) const {
  if (text) throw FormatError(path.string() + ":" + std::to_string(loc) + ": " + what);
  throw FormatError(path.string() + ": " + what + " (record at byte " + std::to_string(loc) + ")");
}

void CheckFolder(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder, ec))
    throw FormatError(folder.string() + ": COLMAP model folder not found");
  if (!fs::is_directory(folder, ec))
    throw FormatError(folder.string() + ": expected a COLMAP model folder, found a file");
}

namespace {

template <class Raw, class Id>
void SortAndCheckIds(std::vector<Raw>& v, Id id_of, const Locator& where, const char* what) {
  std::stable_sort(v.begin(), v.end(),
                   [&](const Raw& a, const Raw& b) { return id_of(a) < id_of(b); });
  for (std::size_t i = 1; i < v.size(); ++i)
    if (id_of(v[i]) == id_of(v[i - 1]))
      where.Fail(std::max(v[i].loc, v[i - 1].loc),
                 std::string(what) + " id " + std::to_string(id_of(v[i])) + " is used twice");
}

// Per image, built on first need: 2D point indices by the POINT3D_ID they name.
using NamingIndex =
    std::unordered_map<std::size_t, std::unordered_map<std::int64_t, std::vector<std::size_t>>>;

// The 2D point of images[image] that a track entry (image, idx) of point `point_id` means. COLMAP
// keeps the link both ways (track -> POINT2D_IDX, POINTS2D -> POINT3D_ID) and they agree in its own
// files. Where they disagree the 2D point that names the 3D point wins: some exporters write a
// wrong POINT2D_IDX (the gtsfm palace model has 0 in every track, while POINTS2D names each point
// once, and only those pixels reproject consistently). With no such 2D point, the index stands.
std::optional<std::size_t> Point2DIndex(
    const std::vector<RawImage>& images, std::size_t image, std::int64_t point_id, std::int64_t idx,
    NamingIndex& naming, std::vector<std::pair<std::size_t, std::size_t>>& links_used) {
  const RawImage& im = images[image];
  const bool in_range = idx >= 0 && idx < static_cast<std::int64_t>(im.points2d.size());
  if (in_range && im.point3d_ids[static_cast<std::size_t>(idx)] == point_id)
    return static_cast<std::size_t>(idx);
  auto cached = naming.find(image);
  if (cached == naming.end()) {
    cached =
        naming.emplace(image, std::unordered_map<std::int64_t, std::vector<std::size_t>>()).first;
    for (std::size_t k = 0; k < im.point3d_ids.size(); ++k)
      if (im.point3d_ids[k] >= 0) cached->second[im.point3d_ids[k]].push_back(k);
  }
  // The n-th inconsistent entry of this point in this image takes the n-th 2D point naming it.
  auto used = std::find_if(links_used.begin(), links_used.end(),
                           [&](const auto& u) { return u.first == image; });
  if (used == links_used.end()) used = links_used.insert(links_used.end(), {image, 0});
  const auto named = cached->second.find(point_id);
  if (named != cached->second.end() && used->second < named->second.size())
    return named->second[used->second++];
  if (in_range) return static_cast<std::size_t>(idx);
  return std::nullopt;
}

}  // namespace

SlamMap AssembleMap(std::vector<RawCamera> cameras, std::vector<RawImage> images,
                    std::vector<RawPoint> points, const Locator& cam_file,
                    const Locator& image_file, const Locator& point_file) {
  SortAndCheckIds(
      cameras, [](const RawCamera& c) { return c.camera.id; }, cam_file, "camera");
  SortAndCheckIds(
      images, [](const RawImage& i) { return i.id; }, image_file, "image");
  SortAndCheckIds(
      points, [](const RawPoint& p) { return p.id; }, point_file, "point");
  SlamMap map;
  for (RawCamera& c : cameras) map.cameras.push_back(c.camera);
  std::unordered_map<std::int64_t, std::size_t> image_index;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const RawImage& im = images[i];
    const std::string name = "image " + std::to_string(im.id);
    if (im.camera_id > std::numeric_limits<int>::max() ||
        !map.FindCamera(static_cast<int>(im.camera_id)))
      image_file.Fail(im.loc, name + " refers to camera " + std::to_string(im.camera_id) +
                                  ", which is not in " + cam_file.path.filename().string());
    const auto q = slam_io::QuaternionFromFile(im.q[0], im.q[1], im.q[2], im.q[3]);
    if (!q) image_file.Fail(im.loc, name + ": rotation quaternion is zero or not finite");
    Keyframe k;
    k.id = im.id;
    k.image = im.name;
    k.camera_id = static_cast<int>(im.camera_id);
    k.cam_from_world.rotation = *q;
    k.cam_from_world.translation = im.t;
    map.keyframes.push_back(std::move(k));
    image_index[im.id] = i;
  }
  map.points.reserve(points.size());
  NamingIndex naming;
  for (const RawPoint& rp : points) {
    MapPoint p;
    p.id = rp.id;
    p.position = rp.xyz;
    p.color << rp.rgb[0], rp.rgb[1], rp.rgb[2];
    p.observations.reserve(rp.track.size());
    std::vector<std::pair<std::size_t, std::size_t>> links_used;  // (image, count) for this point
    for (const auto& [image_id, idx] : rp.track) {
      const auto it = image_index.find(image_id);
      if (it == image_index.end())
        point_file.Fail(rp.loc, "point " + std::to_string(rp.id) + ": track refers to image " +
                                    std::to_string(image_id) + ", which is not in " +
                                    image_file.path.filename().string());
      const RawImage& im = images[it->second];
      const std::optional<std::size_t> k =
          Point2DIndex(images, it->second, rp.id, idx, naming, links_used);
      if (!k)
        point_file.Fail(rp.loc, "point " + std::to_string(rp.id) + ": track refers to 2D point " +
                                    std::to_string(idx) + " of image " + std::to_string(image_id) +
                                    ", which has only " + std::to_string(im.points2d.size()));
      p.observations.push_back({image_id, im.points2d[*k]});
      // No first-observer field: the lowest id saw it first (SortKeyframesByCaptureOrder
      // re-derives it when the ids are not in capture order).
      if (p.reference_keyframe == -1 || image_id < p.reference_keyframe)
        p.reference_keyframe = image_id;
    }
    map.points.push_back(std::move(p));
  }
  const std::string why = slam_io::ValidateMap(map);
  if (!why.empty()) throw FormatError(image_file.path.parent_path().string() + ": " + why);
  return map;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

// COLMAP's ids: image and camera ids are 32-bit, -1 means "no point"; names end at a newline (text)
// or NUL (binary).
std::string CheckColmapIds(const SlamMap& map) {
  for (const Camera& c : map.cameras)
    if (c.id < 0)
      return "camera id " + std::to_string(c.id) + " is negative; COLMAP ids are unsigned";
  for (const Keyframe& k : map.keyframes) {
    if (k.id < 0 || k.id > std::numeric_limits<std::int32_t>::max())
      return "keyframe id " + std::to_string(k.id) + " does not fit COLMAP's 32-bit image id";
    if (k.image.find_first_of(std::string("\n\r\0", 3)) != std::string::npos)
      return "keyframe " + std::to_string(k.id) + ": image name contains a line break or NUL";
  }
  for (const MapPoint& p : map.points)
    if (p.id < 0)
      return "point id " + std::to_string(p.id) + " is negative; COLMAP ids are unsigned";
  return {};
}

}  // namespace

Tables BuildTables(const SlamMap& map) {
  std::unordered_map<std::int64_t, std::size_t> keyframe_index;
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) keyframe_index[map.keyframes[i].id] = i;
  Tables t;
  t.points2d.resize(map.keyframes.size());
  t.tracks.resize(map.points.size());
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    const MapPoint& p = map.points[i];
    for (const Observation& o : p.observations) {
      auto& list = t.points2d[keyframe_index.at(o.keyframe_id)];
      t.tracks[i].emplace_back(o.keyframe_id, list.size());
      list.emplace_back(o.pixel, p.id);
    }
  }
  return t;
}

Status CheckWritable(const SlamMap& map, const fs::path& folder) {
  std::string why = slam_io::ValidateMap(map);
  if (why.empty()) why = CheckColmapIds(map);
  if (!why.empty()) return Error{folder.string() + ": cannot write COLMAP model: " + why};
  return Ok{};
}

Status WriteAll(const fs::path& folder, const char* ext, const std::string (&files)[3]) {
  const char* names[3] = {"cameras", "images", "points3D"};
  for (int k = 0; k < 3; ++k) {
    Status s = WriteFileAtomic(folder / (std::string(names[k]) + ext), files[k]);
    if (!s.ok()) return s;
  }
  return Ok{};
}

}  // namespace plumbline::colmap_io
