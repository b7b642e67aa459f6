// Loading and exporting CadModels through assimp 5.2. The element rules, frames and units are
// described in docs/cad-model.md; the node trees they were derived from are in shared/FORMATS.md.
#include "plumbline/cad/cad_io.hpp"

#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/metadata.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>

// Debian's assimp 5.2 is built with ASSIMP_BUILD_DEBUG, so its internal checks (ai_assert) stay
// on, and a failed one prints "ai_assert failure in ..." and aborts: a damaged PLY file ended the
// whole program that way (found by fuzzing, tests/fuzz/corpus/cad/assimp-ply-assert-abort). The
// library calls this function, which it exports, through its PLT, so this definition in the
// program replaces the library's. Inside LoadCadModel's ReadFile a failed check throws, and
// ReadFile (which catches everything) returns no scene; the message is kept for the error. Outside
// a read (a check in a destructor, say) it aborts as the library would have, since throwing there
// could only end the program less clearly.
namespace plumbline::cad_detail {
thread_local bool inside_read = false;
thread_local std::string assert_message;
}  // namespace plumbline::cad_detail

namespace Assimp {
void aiAssertViolation(const char* failed_expression, const char* file, int line) {
  const std::string what = std::string("assimp's internal check failed: ") +
                           (failed_expression ? failed_expression : "?") + " (" +
                           (file ? file : "?") + ":" + std::to_string(line) + ")";
  if (!plumbline::cad_detail::inside_read) {
    std::fprintf(stderr, "%s\n", what.c_str());
    std::abort();
  }
  plumbline::cad_detail::assert_message = what;
  throw std::runtime_error(what);
}
}  // namespace Assimp

namespace plumbline {

namespace fs = std::filesystem;

namespace {

// No aiProcess_PreTransformVertices: it collapses the node tree, and the nodes are the elements.
constexpr unsigned kImportFlags =
    aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsIfcFile(const fs::path& path) {
  const std::string ext = Lower(path.extension().string());
  return ext == ".ifc" || ext == ".ifczip" || ext == ".ifcxml";
}

// assimp 5.2's PLY reader never returns on a header without its "end_header" line: it reads the
// file's end over and over (found by fuzzing: tests/fuzz/corpus/cad/assimp-ply-header-hang). The
// PLY format ends every header with that line, so a file without one is refused before assimp
// sees it. Headers are short; the first MiB is searched.
Status CheckPlyHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(3, '\0');  // the magic first: only a PLY file is read further
  in.read(head.data(), 3);
  head.resize(static_cast<std::size_t>(in.gcount()));
  const bool ply_extension = Lower(path.extension().string()) == ".ply";
  if (!ply_extension && head != "ply") return Ok{};  // not a PLY file
  head.resize(1 << 20);
  in.read(head.data() + 3, static_cast<std::streamsize>(head.size() - 3));
  head.resize(3 + static_cast<std::size_t>(in.gcount()));
  bool found = false;  // "end_header" at a line's start, then only blanks to the line's end
  for (std::size_t at = head.find("end_header"); at != std::string::npos && !found;
       at = head.find("end_header", at + 1)) {
    if (at == 0 || head[at - 1] != '\n') continue;
    std::size_t end = at + 10;
    while (end < head.size() && (head[end] == ' ' || head[end] == '\t' || head[end] == '\r')) ++end;
    found = end == head.size() || head[end] == '\n';
  }
  if (!found) {
    return Error{path.string() + ": damaged PLY file: its header has no \"end_header\" line"};
  }
  return Ok{};
}

// Spatial structure, not products: a camera never sees "a storey", only what it contains.
bool IsSpatialContainer(const std::string& ifc_type) {
  return ifc_type == "IfcProject" || ifc_type == "IfcSite" || ifc_type == "IfcBuilding" ||
         ifc_type == "IfcBuildingStorey";
}

// Type and GlobalId of a node name: the IFC form when it parses, otherwise an "Ifc..." prefix
// alone (names such as "IfcWall_north" written by hand or by other tools).
void TypeAndGuidFromName(const std::string& name, std::string* type, std::string* guid) {
  if (ParseIfcNodeName(name, type, guid)) return;
  guid->clear();
  const std::size_t end = name.find('_');
  if (end != std::string::npos && end > 3 && name.compare(0, 3, "Ifc") == 0) {
    *type = name.substr(0, end);
  } else {
    type->clear();
  }
}

// A metadata number of whatever type the importer stored it as (FBX writes some as int32, some
// as float or double depending on the file's version).
std::optional<double> MetadataNumber(const aiMetadata* meta, const char* key) {
  if (!meta) return std::nullopt;
  for (unsigned i = 0; i < meta->mNumProperties; ++i) {
    if (std::string_view(meta->mKeys[i].C_Str()) != key) continue;
    const aiMetadataEntry& e = meta->mValues[i];
    if (!e.mData) return std::nullopt;
    switch (e.mType) {
      case AI_BOOL:
        return *static_cast<const bool*>(e.mData) ? 1.0 : 0.0;
      case AI_INT32:
        return *static_cast<const int32_t*>(e.mData);
      case AI_UINT64:
        return static_cast<double>(*static_cast<const uint64_t*>(e.mData));
      case AI_FLOAT:
        return *static_cast<const float*>(e.mData);
      case AI_DOUBLE:
        return *static_cast<const double*>(e.mData);
      default:
        return std::nullopt;
    }
  }
  return std::nullopt;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// Exact-equality key for vertex deduplication; -0.0 is folded into +0.0 so that equal positions
// compare equal bit for bit.
struct PositionKey {
  std::array<uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};
struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull ^ (b >> 29);
    return static_cast<std::size_t>(h);
  }
};
PositionKey KeyOf(const Eigen::Vector3d& p) {
  return {{std::bit_cast<uint64_t>(p.x() + 0.0), std::bit_cast<uint64_t>(p.y() + 0.0),
           std::bit_cast<uint64_t>(p.z() + 0.0)}};
}

struct ElementBuilder {
  CadElement element;
  std::unordered_map<PositionKey, int, PositionKeyHash> index_of;

  int AddVertex(const Eigen::Vector3d& p) {
    auto [it, inserted] = index_of.try_emplace(KeyOf(p), static_cast<int>(element.vertices.size()));
    if (inserted) element.vertices.push_back(p);
    return it->second;
  }
};

// Vertices of dropped faces (collapsed, lines, non-finite) would otherwise widen the bbox.
void DropUnusedVertices(CadElement* e) {
  std::vector<int> remap(e->vertices.size(), -1);
  for (const Eigen::Vector3i& t : e->triangles) {
    for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
  }
  int next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] < 0) continue;
    remap[v] = next;
    e->vertices[next++] = e->vertices[v];
  }
  if (next == static_cast<int>(e->vertices.size())) return;
  e->vertices.resize(next);
  for (Eigen::Vector3i& t : e->triangles)
    t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
}

class SceneReader {
 public:
  SceneReader(const aiScene& scene, bool ifc, double metres_per_unit)
      : scene_(scene), ifc_(ifc), scale_(metres_per_unit) {}

  std::vector<ElementBuilder> Read() {
    Walk(*scene_.mRootNode, Eigen::Matrix4d::Identity(), -1);
    return std::move(builders_);
  }

 private:
  int NewElement(const aiNode& node) {
    ElementBuilder b;
    b.element.name = node.mName.C_Str();
    TypeAndGuidFromName(b.element.name, &b.element.type, &b.element.guid);
    builders_.push_back(std::move(b));
    return static_cast<int>(builders_.size()) - 1;
  }

  // `owner` is the element whose subtree we are in, or -1.
  void Walk(const aiNode& node, const Eigen::Matrix4d& parent_from_root, int owner) {
    const Eigen::Matrix4d world_from_node = parent_from_root * ToEigen(node.mTransformation);
    const std::string name = node.mName.C_Str();
    int child_owner = owner;
    int mesh_owner = owner;
    std::string type, guid;
    if (ifc_ && ParseIfcNodeName(name, &type, &guid)) {
      if (IsSpatialContainer(type)) {
        // A container's own meshes (rare) become an element of their own; its children are
        // products and must not be swallowed by it.
        if (node.mNumMeshes > 0) mesh_owner = NewElement(node);
        child_owner = -1;
      } else {
        // Every product starts its own element, even inside another product's subtree: openings
        // under walls, stair flights under stairs, furniture under spaces.
        child_owner = mesh_owner = NewElement(node);
      }
    } else if (owner < 0 && node.mNumMeshes > 0) {
      // Non-IFC files, and IFC helper nodes (IfcMappedItem, $Rel...) found outside any product.
      child_owner = mesh_owner = NewElement(node);
    }
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      if (node.mMeshes[i] >= scene_.mNumMeshes) continue;
      AddMesh(*scene_.mMeshes[node.mMeshes[i]], world_from_node, builders_[mesh_owner]);
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i) {
      Walk(*node.mChildren[i], world_from_node, child_owner);
    }
  }

  void AddMesh(const aiMesh& mesh, const Eigen::Matrix4d& world_from_node, ElementBuilder& b) {
    std::vector<int> index(mesh.mNumVertices, -1);
    std::vector<bool> finite(mesh.mNumVertices, false);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& q = mesh.mVertices[v];
      const Eigen::Vector3d p =
          scale_ * (world_from_node * Eigen::Vector4d(q.x, q.y, q.z, 1.0)).head<3>();
      finite[v] = p.allFinite();
      if (finite[v]) index[v] = b.AddVertex(p);
    }
    const bool with_material = scene_.mNumMaterials > 0;
    // assimp guarantees a valid index; the clamp keeps a broken importer from handing out an
    // index past CadModel::materials.
    const int material = static_cast<int>(std::min(mesh.mMaterialIndex, scene_.mNumMaterials - 1));
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (SortByPType removed most)
      const unsigned* i = face.mIndices;
      if (i[0] >= mesh.mNumVertices || i[1] >= mesh.mNumVertices || i[2] >= mesh.mNumVertices) {
        continue;
      }
      if (!finite[i[0]] || !finite[i[1]] || !finite[i[2]]) continue;
      const Eigen::Vector3i t(index[i[0]], index[i[1]], index[i[2]]);
      // Faces that collapse once positions are merged have no area: nothing to see or hit.
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      b.element.triangles.push_back(t);
      if (with_material) b.element.triangle_material.push_back(material);
    }
  }

  const aiScene& scene_;
  const bool ifc_;
  const double scale_;
  std::vector<ElementBuilder> builders_;
};

}  // namespace

Result<CadModel> LoadCadModelInProcess(const fs::path& path, const CadLoadOptions& options) {
  const Status valid = options.Check();  // a precondition, as it was before Check()
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  PLUMBLINE_CHECK(options.metres_per_unit >= 0.0 && std::isfinite(options.metres_per_unit),
                  "metres_per_unit must be 0 (from the file) or positive");
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{file + ": file not found"};
  if (fs::is_directory(path, ec)) return Error{file + ": is a folder, expected a model file"};
  const auto size = fs::file_size(path, ec);
  if (ec) return Error{file + ": cannot read: " + ec.message()};
  if (size == 0) return Error{file + ": file is empty"};
  if (Status ply = CheckPlyHeader(path); !ply.ok()) return ply.error();

  Assimp::Importer importer;
  // Points and lines are not surfaces; drop them rather than carry empty meshes around.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = nullptr;
  cad_detail::assert_message.clear();
  cad_detail::inside_read = true;
  try {
    scene = importer.ReadFile(file, kImportFlags);
  } catch (const std::exception& e) {  // assimp catches its own, but not every importer's deps
    cad_detail::inside_read = false;
    return Error{file + ": cannot load model: " + e.what()};
  }
  cad_detail::inside_read = false;
  if (!scene && !cad_detail::assert_message.empty()) {
    return Error{file + ": cannot load model (damaged file?): " + cad_detail::assert_message};
  }
  if (!scene) {
    const std::string why = importer.GetErrorString();
    return Error{file + ": cannot load model: " + (why.empty() ? "unknown assimp error" : why)};
  }
  if (!scene->mRootNode) return Error{file + ": model has no node tree"};

  CadModel model;
  model.source = file;
  // FBX's UnitScaleFactor is centimetres per file unit (1 = cm, 100 = m).
  if (auto cm = MetadataNumber(scene->mMetaData, "UnitScaleFactor"); cm && *cm > 0) {
    model.metres_per_unit = *cm * 0.01;
  }
  if (options.metres_per_unit > 0) model.metres_per_unit = options.metres_per_unit;
  if (auto axis = MetadataNumber(scene->mMetaData, "UpAxis"); axis && *axis >= 0 && *axis <= 2) {
    const double sign = MetadataNumber(scene->mMetaData, "UpAxisSign").value_or(1.0) < 0 ? -1 : 1;
    model.up_axis = sign * Eigen::Vector3d::Unit(static_cast<int>(*axis));
    model.up_axis_source = "file metadata";
  }
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    aiString name;
    if (scene->mMaterials[i]->Get(AI_MATKEY_NAME, name) != aiReturn_SUCCESS) name.Clear();
    model.materials.emplace_back(name.C_Str());
  }

  std::vector<ElementBuilder> builders =
      SceneReader(*scene, IsIfcFile(path), model.metres_per_unit).Read();
  for (ElementBuilder& b : builders) {
    CadElement& e = b.element;
    if (e.triangles.empty()) continue;
    if (std::find(options.skip_types.begin(), options.skip_types.end(), e.type) !=
        options.skip_types.end()) {
      continue;
    }
    DropUnusedVertices(&e);
    for (const Eigen::Vector3d& v : e.vertices) e.bbox.extend(v);
    model.elements.push_back(std::move(e));
  }
  if (model.elements.empty()) {
    if (scene->mNumMeshes == 0) return Error{file + ": model has no meshes"};
    return Error{file + ": model has no triangles outside the skipped element types (" +
                 std::to_string(scene->mNumMeshes) + " meshes)"};
  }
  return model;
}

// ---------------------------------------------------------------------------------------------
// Export

namespace {

std::optional<std::string> ExportFormatId(const fs::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".glb") return "glb2";
  if (ext == ".gltf") return "gltf2";
  if (ext == ".obj") return "obj";
  if (ext == ".ply") return "ply";
  return std::nullopt;
}

// The scene's materials, grey, named as the model's (or one "default": exporters need at least
// one material). Returns their names.
std::vector<std::string> AddMaterials(const CadModel& model, aiScene* scene) {
  std::vector<std::string> materials = model.materials;
  if (materials.empty()) materials.push_back("default");
  scene->mNumMaterials = static_cast<unsigned>(materials.size());
  scene->mMaterials = new aiMaterial*[materials.size()];
  for (std::size_t m = 0; m < materials.size(); ++m) {
    scene->mMaterials[m] = new aiMaterial();
    const aiString name(materials[m]);
    scene->mMaterials[m]->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D grey(0.8f, 0.8f, 0.8f, 1.0f);
    scene->mMaterials[m]->AddProperty(&grey, 1, AI_MATKEY_COLOR_DIFFUSE);
  }
  return materials;
}

// The mesh of the element's `triangles` (all of material m), with only the vertices they use.
aiMesh* MakeMesh(const CadElement& e, const std::vector<int>& triangles, unsigned m,
                 const std::string& name) {
  std::vector<int> local(e.vertices.size(), -1);
  std::vector<int> used;
  for (int t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int v = e.triangles[t][k];
      if (local[v] < 0) {
        local[v] = static_cast<int>(used.size());
        used.push_back(v);
      }
    }
  }
  auto* mesh = new aiMesh();
  mesh->mName = aiString(name);  // OBJ writes its "g" lines from mesh names
  mesh->mMaterialIndex = m;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = static_cast<unsigned>(used.size());
  mesh->mVertices = new aiVector3D[used.size()];
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Eigen::Vector3d& p = e.vertices[used[i]];
    mesh->mVertices[i] =
        aiVector3D(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  mesh->mNumFaces = static_cast<unsigned>(triangles.size());
  mesh->mFaces = new aiFace[triangles.size()];
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    aiFace& face = mesh->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) {
      face.mIndices[k] = static_cast<unsigned>(local[e.triangles[triangles[f]][k]]);
    }
  }
  return mesh;
}

// The node of one element, with a mesh per material its triangles use (appended to `meshes`).
aiNode* MakeElementNode(const CadElement& e, const std::string& name, std::size_t material_count,
                        std::vector<aiMesh*>& meshes) {
  std::vector<std::vector<int>> by_material(material_count);
  for (std::size_t t = 0; t < e.triangles.size(); ++t) {
    int m = t < e.triangle_material.size() ? e.triangle_material[t] : 0;
    if (m < 0 || m >= static_cast<int>(material_count)) m = 0;
    by_material[m].push_back(static_cast<int>(t));
  }
  auto* node = new aiNode(name);
  std::vector<unsigned> node_meshes;
  for (std::size_t m = 0; m < by_material.size(); ++m) {
    if (by_material[m].empty()) continue;
    node_meshes.push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(MakeMesh(e, by_material[m], static_cast<unsigned>(m), name));
  }
  node->mNumMeshes = static_cast<unsigned>(node_meshes.size());
  node->mMeshes = new unsigned[node_meshes.size()];
  std::copy(node_meshes.begin(), node_meshes.end(), node->mMeshes);
  return node;
}

// One mesh per (element, material) so that per-triangle materials survive formats that give a
// mesh a single material.
std::unique_ptr<aiScene> BuildScene(const CadModel& model) {
  auto scene = std::make_unique<aiScene>();  // 5.2's constructor allocates mPrivate for Exporter
  const std::vector<std::string> materials = AddMaterials(model, scene.get());
  std::vector<aiMesh*> meshes;
  std::vector<aiNode*> nodes;
  for (std::size_t index = 0; index < model.elements.size(); ++index) {
    const CadElement& e = model.elements[index];
    if (e.triangles.empty()) continue;
    // An unnamed node would merge into the previous group in OBJ and be renamed "node" by the
    // glTF importer; a name made from the index at least keeps the element apart, the same way.
    const std::string name = e.name.empty() ? "element_" + std::to_string(index) : e.name;
    nodes.push_back(MakeElementNode(e, name, materials.size(), meshes));
  }

  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), scene->mMeshes);
  scene->mRootNode = new aiNode("plumbline_cad");
  scene->mRootNode->mNumChildren = static_cast<unsigned>(nodes.size());
  scene->mRootNode->mChildren = new aiNode*[nodes.size()];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i]->mParent = scene->mRootNode;
    scene->mRootNode->mChildren[i] = nodes[i];
  }
  return scene;
}

}  // namespace

Status ExportCadModel(const CadModel& model, const fs::path& path) {
  const std::string file = path.string();
  const auto format = ExportFormatId(path);
  if (!format) {
    return Error{file + ": cannot export to '" + path.extension().string() +
                 "': use .glb, .gltf, .obj or .ply"};
  }
  if (model.TriangleCount() == 0) return Error{file + ": model has no triangles to export"};
  if (!path.has_filename()) return Error{file + ": not a file name"};

  std::error_code ec;
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(folder, ec);
  if (fs::is_directory(path, ec)) return Error{file + ": is a folder"};
  // Exporters may write companions beside the main file (.gltf's .bin, .obj's .mtl) and name them
  // inside it, so the whole set is written into a private folder next to the target under the
  // final names, then renamed into place one file at a time, the main file last.
  std::random_device rd;
  const fs::path staging =
      folder / ("." + path.filename().string() + ".tmp" + std::to_string(rd()));
  if (!fs::create_directory(staging, ec)) {
    return Error{file + ": cannot write in " + folder.string() + ": " + ec.message()};
  }
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{staging};

  const std::unique_ptr<aiScene> scene = BuildScene(model);
  Assimp::Exporter exporter;
  const fs::path staged_main = staging / path.filename();
  aiReturn rc = aiReturn_FAILURE;
  try {
    rc = exporter.Export(scene.get(), *format, staged_main.string());
  } catch (const std::exception& e) {
    return Error{file + ": export failed: " + e.what()};
  }
  if (rc != aiReturn_SUCCESS) {
    const std::string why = exporter.GetErrorString();
    return Error{file + ": export failed: " + (why.empty() ? "unknown assimp error" : why)};
  }
  if (!fs::exists(staged_main, ec)) return Error{file + ": export wrote no file"};

  std::vector<fs::path> companions;
  for (const auto& entry : fs::directory_iterator(staging, ec)) {
    if (entry.path().filename() != path.filename()) companions.push_back(entry.path());
  }
  companions.push_back(staged_main);
  for (const fs::path& staged : companions) {
    fs::rename(staged, folder / staged.filename(), ec);
    if (ec)
      return Error{file + ": cannot move " + staged.filename().string() +
                   " into place: " + ec.message()};
  }
  return Ok{};
}

}  // namespace plumbline
