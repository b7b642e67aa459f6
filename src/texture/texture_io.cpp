// glTF 2.0 binary written directly (spec: registry.khronos.org/glTF/specs/2.0): one JSON chunk, one
// BIN chunk holding, per plane, positions / normals / texture coordinates / indices, then the PNG.
#include "plumbline/texture/texture_io.hpp"

#include <cstring>
#include <system_error>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The atomic write the project already has (util/files.hpp), for byte buffers.
Status WriteBytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  return WriteFileAtomic(file, std::string(bytes.begin(), bytes.end()));
}

void Append(std::vector<std::uint8_t>* buffer, const void* data, size_t bytes) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  buffer->insert(buffer->end(), p, p + bytes);
}

void PadTo4(std::vector<std::uint8_t>* buffer, std::uint8_t fill) {
  while (buffer->size() % 4) buffer->push_back(fill);
}

// plane_<fitted plane>, face_<CAD face chart>, window_<n>_<part> (TexturePlane::ChartName).
std::string PlaneName(const TexturedPlane& p) { return p.plane.ChartName(); }

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963, kFloat = 5126,
              kUnsignedShort = 5123, kUnsignedInt = 5125;

// The BIN chunk as it grows and the glTF arrays that point into it.
struct GlbParts {
  std::vector<std::uint8_t> bin;
  json buffer_views = json::array(), accessors = json::array(), meshes = json::array(),
       nodes = json::array();

  // A buffer view of bin[offset, offset + length); target 0: none (the image). Its index.
  int AddView(size_t offset, size_t length, int target) {
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    if (target) v["target"] = target;
    buffer_views.push_back(v);
    return static_cast<int>(buffer_views.size()) - 1;
  }
};

// Where one chart's vertex attributes and indices lie in the BIN chunk, and its bounds.
struct ChartBytes {
  int count = 0;  // vertices
  size_t positions = 0, normals = 0, uvs = 0, indices = 0, index_bytes = 0;
  bool wide = false;  // 32-bit indices
  Eigen::Vector3f lo, hi;
};

// Appends a chart's positions, normals, texture coordinates and indices to bin, padded to 4.
ChartBytes AppendChartBytes(const ChartMesh& mesh, const Eigen::Vector3f& normal,
                            std::vector<std::uint8_t>* bin_out) {
  std::vector<std::uint8_t>& bin = *bin_out;
  ChartBytes b;
  const int count = static_cast<int>(mesh.positions.size());
  b.count = count;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  b.positions = bin.size();
  for (const auto& c : mesh.positions) {
    const Eigen::Vector3f f = c.cast<float>();
    lo = lo.cwiseMin(f);
    hi = hi.cwiseMax(f);
    Append(&bin, f.data(), 12);
  }
  b.lo = lo;
  b.hi = hi;
  b.normals = bin.size();
  for (int i = 0; i < count; ++i) Append(&bin, normal.data(), 12);
  b.uvs = bin.size();
  for (const auto& uv : mesh.uvs) {
    const Eigen::Vector2f f = uv.cast<float>();
    Append(&bin, f.data(), 8);
  }
  b.indices = bin.size();
  // Counter-clockwise seen from outside: glTF's front face (MeshOf). A wall's grid grows with the
  // square of its openings' edges (a hundred windows: ~64k vertices), so 32-bit indices when
  // 16 bits do not reach.
  const bool wide = count > 65535;
  b.wide = wide;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      if (wide) {
        const std::uint32_t idx = static_cast<std::uint32_t>(t[k]);
        Append(&bin, &idx, 4);
      } else {
        const std::uint16_t idx = static_cast<std::uint16_t>(t[k]);
        Append(&bin, &idx, 2);
      }
    }
  b.index_bytes = bin.size() - b.indices;
  PadTo4(&bin, 0);
  return b;
}

// One chart as a glTF mesh and node: its buffer views, four accessors, one primitive.
void AppendChart(const TexturedPlane& plane, GlbParts* parts) {
  const ChartMesh mesh = MeshOf(plane);
  const Eigen::Vector3f normal = plane.plane.outward_normal.cast<float>();
  const ChartBytes b = AppendChartBytes(mesh, normal, &parts->bin);
  const int count = b.count;
  const Eigen::Vector3f &lo = b.lo, &hi = b.hi;
  const int pv = parts->AddView(b.positions, 12 * count, kArrayBuffer),
            nv = parts->AddView(b.normals, 12 * count, kArrayBuffer);
  const int tv = parts->AddView(b.uvs, 8 * count, kArrayBuffer),
            iv = parts->AddView(b.indices, b.index_bytes, kElementArrayBuffer);
  json& accessors = parts->accessors;
  const int a0 = static_cast<int>(accessors.size());
  accessors.push_back({{"bufferView", pv},
                       {"componentType", kFloat},
                       {"count", count},
                       {"type", "VEC3"},
                       {"min", {lo.x(), lo.y(), lo.z()}},
                       {"max", {hi.x(), hi.y(), hi.z()}}});
  accessors.push_back(
      {{"bufferView", nv}, {"componentType", kFloat}, {"count", count}, {"type", "VEC3"}});
  accessors.push_back(
      {{"bufferView", tv}, {"componentType", kFloat}, {"count", count}, {"type", "VEC2"}});
  accessors.push_back({{"bufferView", iv},
                       {"componentType", b.wide ? kUnsignedInt : kUnsignedShort},
                       {"count", 3 * mesh.triangles.size()},
                       {"type", "SCALAR"}});
  parts->meshes.push_back(
      {{"name", PlaneName(plane)},
       {"primitives",
        {{{"attributes", {{"POSITION", a0}, {"NORMAL", a0 + 1}, {"TEXCOORD_0", a0 + 2}}},
          {"indices", a0 + 3},
          {"material", 0}}}}});
  parts->nodes.push_back(
      {{"name", PlaneName(plane)}, {"mesh", static_cast<int>(parts->meshes.size()) - 1}});
}

// The JSON chunk: one scene of every node, one material textured by the atlas image.
json GltfJson(const GlbParts& parts, int image_view) {
  json scene_nodes = json::array();
  for (size_t i = 0; i < parts.nodes.size(); ++i) scene_nodes.push_back(i);
  return {
      {"asset", {{"version", "2.0"}, {"generator", "plumbline texture"}}},
      {"scene", 0},
      {"scenes", {{{"name", "textured as-built model"}, {"nodes", scene_nodes}}}},
      {"nodes", parts.nodes},
      {"meshes", parts.meshes},
      {"materials",
       {{{"name", "atlas"},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}}},
           {"metallicFactor", 0.0},
           {"roughnessFactor", 1.0}}},
         {"doubleSided", true}}}},
      {"samplers",
       {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}}},
      {"textures", {{{"sampler", 0}, {"source", 0}}}},
      {"images", {{{"name", "atlas"}, {"bufferView", image_view}, {"mimeType", "image/png"}}}},
      {"buffers", {{{"byteLength", parts.bin.size()}}}},
      {"bufferViews", parts.buffer_views},
      {"accessors", parts.accessors},
  };
}

// The GLB container: 12-byte header, the JSON chunk (text padded to 4), the BIN chunk.
std::vector<std::uint8_t> GlbBytes(const std::string& text, const std::vector<std::uint8_t>& bin) {
  std::vector<std::uint8_t> glb;
  auto u32 = [&](std::uint32_t v) { Append(&glb, &v, 4); };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(text.size()));
  u32(0x4E4F534A);  // "JSON"
  Append(&glb, text.data(), text.size());
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(0x004E4942);  // "BIN\0"
  Append(&glb, bin.data(), bin.size());
  return glb;
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodeAtlasPng(const TexturedModel& model) {
  PLUMBLINE_CHECK(static_cast<int>(model.atlas_rgb.size()) ==
                  model.atlas_width * model.atlas_height * 3);
  cv::Mat rgb(model.atlas_height, model.atlas_width, CV_8UC3,
              const_cast<std::uint8_t*>(model.atlas_rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  // Level 1: these atlases are photographs; higher levels cost seconds for a few per cent.
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    return Error{"PNG encoding of the " + std::to_string(model.atlas_width) + "x" +
                 std::to_string(model.atlas_height) + " atlas failed"};
  return png;
}

Status WriteGlb(const TexturedModel& model, const fs::path& file) {
  auto png = EncodeAtlasPng(model);
  if (!png) return Error{file.string() + ": " + png.error().message};
  GlbParts parts;
  for (const TexturedPlane& plane : model.planes) AppendChart(plane, &parts);
  const size_t image_offset = parts.bin.size();
  Append(&parts.bin, png->data(), png->size());
  const int image_view = parts.AddView(image_offset, png->size(), 0);
  PadTo4(&parts.bin, 0);

  const json gltf = GltfJson(parts, image_view);
  std::string text = gltf.dump();
  while (text.size() % 4) text.push_back(' ');
  return WriteBytes(file, GlbBytes(text, parts.bin));
}

Status WriteObj(const TexturedModel& model, const fs::path& file) {
  auto png = EncodeAtlasPng(model);
  if (!png) return Error{file.string() + ": " + png.error().message};
  const std::string stem = file.stem().string();
  const fs::path mtl = fs::path(file).replace_extension(".mtl");
  const fs::path png_file = fs::path(file).replace_extension(".png");
  std::string obj =
      "# plumbline texture: textured as-built model, CAD frame, metres\nmtllib " + stem + ".mtl\n";
  char line[160];
  int base = 1, normal_index = 0;
  for (const TexturedPlane& plane : model.planes) {
    obj += "o " + PlaneName(plane) + "\n";
    const ChartMesh mesh = MeshOf(plane);
    for (const auto& c : mesh.positions) {
      std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", c.x(), c.y(), c.z());
      obj += line;
    }
    // OBJ texture coordinates start at the image's bottom-left.
    for (const auto& uv : mesh.uvs) {
      std::snprintf(line, sizeof line, "vt %.8f %.8f\n", uv.x(), 1.0 - uv.y());
      obj += line;
    }
    const Eigen::Vector3d& n = plane.plane.outward_normal;
    std::snprintf(line, sizeof line, "vn %.6f %.6f %.6f\nusemtl atlas\n", n.x(), n.y(), n.z());
    obj += line;
    ++normal_index;  // one normal per chart
    for (const Eigen::Vector3i& t : mesh.triangles) {
      std::snprintf(line, sizeof line, "f %d/%d/%d %d/%d/%d %d/%d/%d\n", base + t[0], base + t[0],
                    normal_index, base + t[1], base + t[1], normal_index, base + t[2], base + t[2],
                    normal_index);
      obj += line;
    }
    base += static_cast<int>(mesh.positions.size());
  }
  const std::string mtl_text =
      "newmtl atlas\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " + stem + ".png\n";
  if (auto s = WriteBytes(png_file, *png); !s) return s;
  if (auto s = WriteFileAtomic(mtl, mtl_text); !s) return s;
  return WriteFileAtomic(file, obj);
}

Status WriteTexturedModel(const TexturedModel& model, const fs::path& file) {
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".glb") return WriteGlb(model, file);
  if (ext == ".obj") return WriteObj(model, file);
  return Error{file.string() + ": unknown model format '" + ext + "' (use .glb or .obj)"};
}

}  // namespace plumbline
