// A project from files (issue 12): every input checked before anything is written, on the tiny
// site's real files (model.glb, JPEG keyframes, the COLMAP text map), and relinking moved inputs.
#include "plumbline/inputs/project_inputs.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/image/image_size.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/slam/map_parts.hpp"
#include "temp_dir.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

const fs::path kTiny = fs::path(PLUMBLINE_BINARY_DIR) / "test-sites/tiny";

// In the build tree, beside the tiny site: the project stores its inputs relative to itself.
struct Scratch : test::TempDir {
  explicit Scratch(const std::string& name)
      : test::TempDir(name, fs::path(PLUMBLINE_BINARY_DIR) / "test-scratch") {}
};

// A copy of the tiny site's images, so that a test may remove or change some.
fs::path CopyImages(const Scratch& s) {
  const fs::path to = s / "images";
  fs::copy(kTiny / "images", to, fs::copy_options::recursive);
  return to;
}

ProjectInputs TinyInputs() {
  return {kTiny / "cad/model.glb", kTiny / "images", kTiny / "map/colmap"};
}

TEST(NewProject, FromTheTinySitesFiles) {
  Scratch s("from-files");
  const fs::path file = s / "p.plumbline";
  const Result<NewProjectReport> r = MakeNewProject(TinyInputs(), file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Result<SlamMap> map = ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(map.ok());
  EXPECT_FALSE(r->project.registered);
  EXPECT_EQ(r->project.map.keyframes.size(), map->keyframes.size());
  EXPECT_EQ(r->project.map.points.size(), map->points.size());
  EXPECT_EQ(r->images_checked, static_cast<int>(map->keyframes.size()));
  EXPECT_GT(r->cad_elements, 20u);
  // Stored relative to the project file (they share the build folder), found again from there.
  EXPECT_FALSE(fs::path(r->project.cad_model).is_absolute()) << r->project.cad_model;
  EXPECT_EQ(ResolveInputPath(r->project.cad_model, file),
            fs::absolute(kTiny / "cad/model.glb").lexically_normal());
  EXPECT_EQ(ResolveInputPath(r->project.images_dir, file),
            fs::absolute(kTiny / "images").lexically_normal());
  EXPECT_NE(r->project.cad_fingerprint.find(std::to_string(r->cad_elements) + " elements"),
            std::string::npos);
  // Nothing was written: MakeNewProject only checks and builds.
  EXPECT_FALSE(fs::exists(file));
}

TEST(NewProject, MissingImagesAreNamedAndCounted) {
  Scratch s("missing-images");
  const fs::path images = CopyImages(s);
  const Result<SlamMap> map = ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(map.ok());
  for (int k = 0; k < 7; ++k) fs::remove(images / map->keyframes[k].image);
  ProjectInputs in = TinyInputs();
  in.images_dir = images;
  const Result<NewProjectReport> r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("7 of the map's " + std::to_string(map->keyframes.size())), std::string::npos)
      << m;
  EXPECT_NE(m.find(map->keyframes[0].image), std::string::npos) << m;
  EXPECT_NE(m.find(", ..."), std::string::npos) << m;  // five named, two more
  EXPECT_EQ(m.find(map->keyframes[6].image), std::string::npos) << m;
}

TEST(NewProject, ImagesOfAnotherSizeAreRefused) {
  Scratch s("resized");
  const fs::path images = CopyImages(s);
  const Result<SlamMap> map = ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(map.ok());
  const fs::path victim = images / map->keyframes[3].image;
  cv::Mat img = cv::imread(victim.string());
  cv::resize(img, img, cv::Size(img.cols / 2, img.rows / 2));
  cv::imwrite(victim.string(), img);
  ProjectInputs in = TinyInputs();
  in.images_dir = images;
  const Result<NewProjectReport> r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(map->keyframes[3].image), std::string::npos)
      << r.error().message;
  EXPECT_NE(r.error().message.find(std::to_string(img.cols) + "x" + std::to_string(img.rows)),
            std::string::npos)
      << r.error().message;
}

TEST(NewProject, BadInputsNameWhatIsWrong) {
  Scratch s("bad");
  ProjectInputs in = TinyInputs();
  in.images_dir = s / "no-such-folder";
  Result<NewProjectReport> r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no-such-folder: images folder not found"), std::string::npos)
      << r.error().message;

  in = TinyInputs();
  in.model = s / "model.ifc";
  std::ofstream(in.model) << "ISO-10303-21;\nHEADER;\n";  // truncated IFC
  r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("model.ifc"), std::string::npos) << r.error().message;

  in = TinyInputs();
  in.map = s / "no-map";
  r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no-map"), std::string::npos) << r.error().message;

  // A map with one keyframe cannot be registered.
  Result<SlamMap> map = ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(map.ok());
  map->keyframes.resize(1);
  for (MapPoint& p : map->points) {
    std::erase_if(p.observations,
                  [&](const Observation& o) { return o.keyframe_id != map->keyframes[0].id; });
    p.reference_keyframe = map->keyframes[0].id;
  }
  std::erase_if(map->points, [](const MapPoint& p) { return p.observations.empty(); });
  ASSERT_TRUE(WriteMapJson(*map, s / "one.json").ok());
  in = TinyInputs();
  in.map = s / "one.json";
  r = MakeNewProject(in, s / "p.plumbline");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("at least two"), std::string::npos) << r.error().message;
}

TEST(NewProject, APlumblineMapFolderKeepsEveryModelOfASplitReconstruction) {
  Scratch s("map-folder");
  // The tiny site's map as two models, as COLMAP splits a reconstruction (each model numbers its
  // points from 1; ids of images are the database's).
  auto whole = ReadColmapText(kTiny / "map/colmap");
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  const std::size_t n = whole->keyframes.size();
  std::vector<bool> first(n, false);
  for (std::size_t k = 0; k < n / 2; ++k) first[k] = true;
  std::vector<bool> second(first.size());
  for (std::size_t k = 0; k < n; ++k) second[k] = !first[k];
  SlamMap a = SubMap(*whole, first), b = SubMap(*whole, second);
  for (SlamMap* m : {&a, &b})
    for (std::size_t i = 0; i < m->points.size(); ++i)
      m->points[i].id = static_cast<std::int64_t>(i) + 1;
  ASSERT_TRUE(WriteColmapText(a, s / "maps/models/0").ok());
  ASSERT_TRUE(WriteColmapText(b, s / "maps/models/1").ok());
  std::ofstream(s / "maps/map.json")
      << R"({"format":"plumbline-colmap-maps","models":[{"folder":"models/0","images":["a"]},)"
      << R"({"folder":"models/1","images":["e"]}],"images_left_out":["h.jpg"]})";
  const Result<MapInput> in = ReadMapInput(s / "maps");
  ASSERT_TRUE(in.ok()) << in.error().message;
  EXPECT_EQ(in->source, s / "maps");
  EXPECT_EQ(in->map.keyframes.size(), n);
  EXPECT_EQ(in->map.points.size(), a.points.size() + b.points.size());
  EXPECT_EQ(PartCount(KeyframeParts(in->map)), 2);
  ASSERT_EQ(in->notes.size(), 2u);
  EXPECT_NE(in->notes[0].find("1 images are in no"), std::string::npos) << in->notes[0];
  EXPECT_NE(in->notes[1].find("split into 2 models (10, 10 images), all kept"), std::string::npos)
      << in->notes[1];
  // A model folder that is not there is named.
  fs::remove_all(s / "maps/models/1");
  const Result<MapInput> broken = ReadMapInput(s / "maps");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("models/1"), std::string::npos) << broken.error().message;
}

TEST(Relink, TheSameModelAndImagesAreAcceptedOthersRefused) {
  Scratch s("relink");
  const fs::path file = s / "p.plumbline";
  Result<NewProjectReport> made = MakeNewProject(TinyInputs(), file);
  ASSERT_TRUE(made.ok()) << made.error().message;
  ProjectData p = made->project;
  EXPECT_TRUE(MissingInputs(p, file).empty());
  // The inputs move.
  fs::copy_file(kTiny / "cad/model.glb", s / "moved.glb");
  const fs::path images = CopyImages(s);
  p.cad_model = "gone/model.glb";
  p.images_dir = "gone/images";
  const std::vector<MissingInput> missing = MissingInputs(p, file);
  ASSERT_EQ(missing.size(), 2u);
  EXPECT_EQ(missing[0].input, "model");
  EXPECT_EQ(missing[0].path, (s.path() / "gone/model.glb").lexically_normal().string());
  EXPECT_EQ(missing[1].input, "images");
  // Another model (the real duplex IFC) is not the project's.
  const ProjectData before = p;
  Result<std::vector<std::string>> r =
      RelinkProject(p, file, {fs::path(PLUMBLINE_SHARED_DIR) / "data/ifc/duplex.ifc", images});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("not the project's model"), std::string::npos)
      << r.error().message;
  EXPECT_EQ(p.cad_model, before.cad_model);  // nothing changed
  EXPECT_EQ(p.images_dir, before.images_dir);
  // Images that are not the map's are refused too.
  fs::remove(images / p.map.keyframes[2].image);
  r = RelinkProject(p, file, {{}, images});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("missing"), std::string::npos) << r.error().message;
  fs::copy_file(kTiny / "images" / p.map.keyframes[2].image, images / p.map.keyframes[2].image);
  // The right ones are taken, stored relative to the project file.
  r = RelinkProject(p, file, {s / "moved.glb", images});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->size(), 2u);
  EXPECT_EQ(p.cad_model, "moved.glb");
  EXPECT_EQ(p.images_dir, "images");
  EXPECT_TRUE(MissingInputs(p, file).empty());
}

TEST(CadFingerprint, StableAcrossLoadsAndFormats) {
  Scratch s("fingerprint");
  const Result<CadModel> a = LoadCadModel(kTiny / "cad/model.glb");
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(ExportCadModel(*a, s / "again.obj").ok());
  const Result<CadModel> b = LoadCadModel(s / "again.obj");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(CadFingerprint(*a), CadFingerprint(*b));
  CadModel c = *a;
  c.elements.back().name += "x";
  EXPECT_NE(CadFingerprint(*a), CadFingerprint(c));
}

TEST(ImageSize, JpegAndPngHeadersAgreeWithTheDecoder) {
  Scratch s("sizes");
  cv::Mat img(123, 457, CV_8UC3, cv::Scalar(10, 200, 30));
  cv::imwrite((s / "a.jpg").string(), img);
  cv::imwrite((s / "a.png").string(), img);
  cv::imwrite((s / "a.bmp").string(), img);
  for (const char* name : {"a.jpg", "a.png", "a.bmp"}) {
    const Result<Eigen::Vector2i> size = ReadImageSize(s / name);
    ASSERT_TRUE(size.ok()) << name << ": " << size.error().message;
    EXPECT_EQ(*size, Eigen::Vector2i(457, 123)) << name;
  }
  // A JPEG cut before its frame header, an empty file, a text file.
  std::ifstream in(s / "a.jpg", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(s / "cut.jpg", std::ios::binary) << bytes.substr(0, 6);
  std::ofstream(s / "empty.jpg");
  std::ofstream(s / "text.jpg") << "not an image";
  for (const char* name : {"cut.jpg", "empty.jpg", "text.jpg", "none.jpg"}) {
    const Result<Eigen::Vector2i> size = ReadImageSize(s / name);
    ASSERT_FALSE(size.ok()) << name;
    EXPECT_NE(size.error().message.find(name), std::string::npos) << size.error().message;
  }
}

}  // namespace
}  // namespace plumbline
