// The textured model written as .glb and .obj and read back with assimp: meshes, texture
// coordinates, the material's texture and the atlas it decodes to.
#include "plumbline/texture/texture_io.hpp"

#include <gtest/gtest.h>

#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <random>

namespace plumbline {
namespace {

namespace fs = std::filesystem;

// Two planes, a 40x20 and a 10x30 chart, with a random atlas: the writers' input in miniature.
TexturedModel SmallModel() {
  TextureOptions o;
  TexturedModel m;
  m.texel_size_m = 0.05;
  m.atlas_width = 64;
  m.atlas_height = 32;
  std::mt19937 rng(3);
  m.atlas_rgb.resize(64 * 32 * 3);
  for (auto& b : m.atlas_rgb) b = static_cast<std::uint8_t>(rng());
  m.atlas_mask.assign(64 * 32, 255);
  TexturedPlane a;
  a.plane.plane = 0;
  a.plane.width_m = 2.0;
  a.plane.height_m = 1.0;
  a.plane.outward_normal = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // x right, y down, z into the facade (-z)
  a.plane.cad_from_plane = Rigid3d(Eigen::Quaterniond(R), Eigen::Vector3d(0, 3, 0));
  a.atlas_x = 2, a.atlas_y = 2, a.width_px = 40, a.height_px = 20;
  a.uv = {Eigen::Vector2d(2 / 64.0, 2 / 32.0), Eigen::Vector2d(42 / 64.0, 2 / 32.0),
          Eigen::Vector2d(42 / 64.0, 22 / 32.0), Eigen::Vector2d(2 / 64.0, 22 / 32.0)};
  TexturedPlane b = a;
  b.plane.plane = 5;
  b.plane.width_m = 0.5;
  b.plane.height_m = 1.5;
  b.plane.cad_from_plane.translation = Eigen::Vector3d(3, 3, 0.25);
  b.atlas_x = 46, b.atlas_y = 1, b.width_px = 10, b.height_px = 30;
  b.uv = {Eigen::Vector2d(46 / 64.0, 1 / 32.0), Eigen::Vector2d(56 / 64.0, 1 / 32.0),
          Eigen::Vector2d(56 / 64.0, 31 / 32.0), Eigen::Vector2d(46 / 64.0, 31 / 32.0)};
  m.planes = {a, b};
  return m;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("plumbline-texture-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Checks what assimp read against the model; returns the imported UV of the first mesh's vertices.
void ExpectScene(const aiScene* scene, const TexturedModel& model) {
  ASSERT_NE(scene, nullptr) << aiGetErrorString();
  ASSERT_EQ(scene->mNumMeshes, model.planes.size());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    EXPECT_EQ(mesh->mNumFaces, 2u);
    ASSERT_TRUE(mesh->HasTextureCoords(0));
    // Each vertex's position is a corner of one of the planes, with that corner's uv (assimp
    // delivers v from the bottom, OpenGL's convention, for both formats).
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const Eigen::Vector3d p(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
      const Eigen::Vector2d uv(mesh->mTextureCoords[0][v].x, 1.0 - mesh->mTextureCoords[0][v].y);
      bool matched = false;
      for (const auto& plane : model.planes) {
        const auto corners = plane.plane.CornersInCad();
        for (int c = 0; c < 4; ++c)
          if ((corners[c] - p).norm() < 1e-5 && (plane.uv[c] - uv).norm() < 1e-6) matched = true;
      }
      EXPECT_TRUE(matched) << "vertex " << p.transpose() << " uv " << uv.transpose();
    }
    const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
    const unsigned textures = material->GetTextureCount(aiTextureType_DIFFUSE) +
                              material->GetTextureCount(aiTextureType_BASE_COLOR);
    EXPECT_GE(textures, 1u);
  }
}

cv::Mat DiffuseTexture(const aiScene* scene, const fs::path& folder) {
  const aiMaterial* material = scene->mMaterials[scene->mMeshes[0]->mMaterialIndex];
  aiString path;
  if (material->GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS &&
      material->GetTexture(aiTextureType_BASE_COLOR, 0, &path) != AI_SUCCESS)
    return {};
  if (const aiTexture* embedded = scene->GetEmbeddedTexture(path.C_Str())) {
    if (embedded->mHeight != 0) return {};  // not a compressed image
    const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8U, embedded->pcData);
    return cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  return cv::imread((folder / path.C_Str()).string(), cv::IMREAD_COLOR);
}

TEST(TextureIo, GlbReimportsWithItsEmbeddedAtlas) {
  const TexturedModel model = SmallModel();
  const fs::path dir = TempDir("glb");
  ASSERT_TRUE(WriteGlb(model, dir / "model.glb").ok());
  const aiScene* scene = aiImportFile((dir / "model.glb").c_str(), aiProcess_Triangulate);
  ExpectScene(scene, model);
  ASSERT_NE(scene, nullptr);
  EXPECT_EQ(scene->mNumTextures, 1u);
  const cv::Mat atlas = DiffuseTexture(scene, dir);
  ASSERT_FALSE(atlas.empty());
  EXPECT_EQ(atlas.cols, model.atlas_width);
  EXPECT_EQ(atlas.rows, model.atlas_height);
  // PNG is lossless: the atlas comes back byte for byte (BGR from OpenCV).
  const cv::Vec3b px = atlas.at<cv::Vec3b>(5, 7);
  const size_t i = (5 * 64 + 7) * 3;
  EXPECT_EQ(px[2], model.atlas_rgb[i]);
  EXPECT_EQ(px[1], model.atlas_rgb[i + 1]);
  EXPECT_EQ(px[0], model.atlas_rgb[i + 2]);
  aiReleaseImport(scene);
  EXPECT_FALSE(fs::exists(dir / "model.glb.partial"));
  fs::remove_all(dir);
}

TEST(TextureIo, ObjReimportsWithMtlAndPng) {
  const TexturedModel model = SmallModel();
  const fs::path dir = TempDir("obj");
  ASSERT_TRUE(WriteTexturedModel(model, dir / "facade.obj").ok());
  EXPECT_TRUE(fs::exists(dir / "facade.mtl"));
  EXPECT_TRUE(fs::exists(dir / "facade.png"));
  const aiScene* scene = aiImportFile((dir / "facade.obj").c_str(), aiProcess_Triangulate);
  ExpectScene(scene, model);
  ASSERT_NE(scene, nullptr);
  const cv::Mat atlas = DiffuseTexture(scene, dir);
  ASSERT_FALSE(atlas.empty());
  EXPECT_EQ(atlas.cols, model.atlas_width);
  EXPECT_EQ(atlas.rows, model.atlas_height);
  aiReleaseImport(scene);
  fs::remove_all(dir);
}

// Area of a mesh's triangles, and whether each faces `outward` (counter-clockwise from outside).
double AreaFacing(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& t,
                  const Eigen::Vector3d& outward, bool* all_facing) {
  double area = 0;
  *all_facing = true;
  for (const auto& f : t) {
    const Eigen::Vector3d cross = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]);
    area += 0.5 * cross.norm();
    if (cross.dot(outward) <= 0) *all_facing = false;
  }
  return area;
}

TEST(TextureIo, HolesAreCutOutOfTheWrittenQuads) {
  // A window opening in the 2 x 1 m plane: the mesh is the rectangle less the hole, every vertex
  // keeps the texture coordinate its plane position has, and the .glb carries exactly that.
  TexturedModel model = SmallModel();
  TexturedPlane& wall = model.planes[0];
  wall.plane.holes = {Eigen::AlignedBox2d(Eigen::Vector2d(0.5, 0.25), Eigen::Vector2d(1.0, 0.75))};
  const ChartMesh mesh = MeshOf(wall);
  bool facing = false;
  EXPECT_NEAR(AreaFacing(mesh.positions, mesh.triangles, wall.plane.outward_normal, &facing),
              2.0 - 0.25, 1e-9);
  EXPECT_TRUE(facing);
  const Rigid3d plane_from_cad = wall.plane.cad_from_plane.inverse();
  auto uv_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = plane_from_cad * p;
    return Eigen::Vector2d(wall.uv[0] + q.x() / 2.0 * (wall.uv[1] - wall.uv[0]) +
                           q.y() / 1.0 * (wall.uv[3] - wall.uv[0]));
  };
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    EXPECT_LT((mesh.uvs[i] - uv_of(mesh.positions[i])).norm(), 1e-12);
  for (const auto& f : mesh.triangles) {
    const Eigen::Vector3d c =
        plane_from_cad * ((mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]) / 3);
    EXPECT_FALSE(wall.plane.holes[0].contains(c.head<2>())) << "a triangle covers the hole";
  }
  // A hole on the border (a window cut at the rectangle's edge) leaves no sliver triangles.
  TexturedPlane edge = wall;
  edge.plane.holes = {Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.4, 1.0))};
  const ChartMesh edge_mesh = MeshOf(edge);
  EXPECT_NEAR(
      AreaFacing(edge_mesh.positions, edge_mesh.triangles, wall.plane.outward_normal, &facing),
      2.0 - 0.4, 1e-9);
  EXPECT_EQ(edge_mesh.triangles.size(), 2u);
  // Without holes: the two triangles of the quad.
  EXPECT_EQ(MeshOf(model.planes[1]).triangles.size(), 2u);

  const fs::path dir = TempDir("holes");
  ASSERT_TRUE(WriteGlb(model, dir / "model.glb").ok());
  const aiScene* scene = aiImportFile((dir / "model.glb").c_str(), aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr) << aiGetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 2u);
  const aiMesh* m = scene->mMeshes[0];
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    v.emplace_back(m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z);
    const Eigen::Vector2d uv(m->mTextureCoords[0][i].x, 1.0 - m->mTextureCoords[0][i].y);
    EXPECT_LT((uv - uv_of(v.back())).norm(), 1e-6);
  }
  for (unsigned f = 0; f < m->mNumFaces; ++f)
    t.emplace_back(m->mFaces[f].mIndices[0], m->mFaces[f].mIndices[1], m->mFaces[f].mIndices[2]);
  EXPECT_NEAR(AreaFacing(v, t, wall.plane.outward_normal, &facing), 1.75, 1e-5);
  EXPECT_TRUE(facing);
  aiReleaseImport(scene);
  fs::remove_all(dir);
}

TEST(TextureIo, ManyOpeningsTake32BitIndices) {
  // 16 x 12 openings with edges a millimetre apart (found in a texture, never equal): the wall's
  // grid has (2 * 192 + 2)^2 lines' crossings, past 16-bit indices.
  TexturedModel model = SmallModel();
  TexturedPlane& wall = model.planes[0];
  wall.plane.width_m = 50;
  wall.plane.height_m = 38;
  double holes_area = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 12; ++j) {
      const Eigen::Vector2d lo(1 + 3 * i + 0.001 * j, 1 + 3 * j + 0.001 * i);
      wall.plane.holes.emplace_back(lo, lo + Eigen::Vector2d(1.5, 1.2));
      holes_area += 1.5 * 1.2;
    }
  const ChartMesh mesh = MeshOf(wall);
  ASSERT_GT(mesh.positions.size(), 65535u);
  const fs::path dir = TempDir("wide");
  ASSERT_TRUE(WriteGlb(model, dir / "model.glb").ok());
  const aiScene* scene = aiImportFile((dir / "model.glb").c_str(), aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr) << aiGetErrorString();
  const aiMesh* m = scene->mMeshes[0];
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  for (unsigned i = 0; i < m->mNumVertices; ++i)
    v.emplace_back(m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z);
  for (unsigned f = 0; f < m->mNumFaces; ++f)
    t.emplace_back(m->mFaces[f].mIndices[0], m->mFaces[f].mIndices[1], m->mFaces[f].mIndices[2]);
  bool facing = false;
  EXPECT_NEAR(AreaFacing(v, t, wall.plane.outward_normal, &facing), 50 * 38 - holes_area, 1e-2);
  EXPECT_TRUE(facing);
  aiReleaseImport(scene);
  fs::remove_all(dir);
}

TEST(TextureIo, UnknownExtensionAndUnwritableFolderAreErrors) {
  const TexturedModel model = SmallModel();
  const auto ply = WriteTexturedModel(model, fs::temp_directory_path() / "x.ply");
  ASSERT_FALSE(ply.ok());
  EXPECT_NE(ply.error().message.find(".glb or .obj"), std::string::npos);
  const auto denied = WriteGlb(model, "/proc/plumbline-no-such/model.glb");
  ASSERT_FALSE(denied.ok());
  EXPECT_NE(denied.error().message.find("model.glb"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
