// BCF-XML out and back: every file plumbline writes validates against buildingSMART's schemas
// (xmllint, ../shared/data/bcf), and a topic written by another tool reads back.
#include "plumbline/bcf/bcf.hpp"

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "plumbline/bcf/ifc_guid.hpp"

namespace plumbline {
namespace {
namespace fs = std::filesystem;

const fs::path kBcf = PLUMBLINE_SHARED_DIR "/data/bcf";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("plumbline_bcf_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

BcfTopic SampleTopic() {
  BcfTopic t;
  t.guid = UuidString(NameUuid("test topic"));
  t.title = "IfcWindow N1-01 built 18.2 cm wider than designed";
  t.description = "Design 1.200 x 1.500 m; measured 1.382 \u00b1 0.004 x 1.501 \u00b1 0.004 m <&>";
  t.creation_date = "2026-12-22T10:00:00Z";
  t.creation_author = "plumbline test";
  t.labels = {"plumbline", "width"};
  t.ifc_file = "duplex.ifc";
  t.ifc_project = "0M3sBKKt51Ixw9KIdcyArC";
  BcfViewpoint v;
  v.guid = UuidString(NameUuid("test viewpoint"));
  v.snapshot_file = "snapshot.png";
  v.snapshot_png = {0x89, 'P', 'N', 'G'};
  v.selection = {"1hOSvn6df7F8_7GcBWlR72"};
  v.camera = BcfPerspectiveCamera{{1.5, -12.25, 4},
                                  Eigen::Vector3d(0, 1, -0.1).normalized(),
                                  Eigen::Vector3d(0, 0.1, 1).normalized(),
                                  45,
                                  1.5};
  t.viewpoints = {v};
  return t;
}

// xmllint's verdict on `file` against `schema` (0 = valid).
int Validate(const fs::path& file, const fs::path& schema) {
  const std::string command =
      "xmllint --noout --schema '" + schema.string() + "' '" + file.string() + "' > /dev/null 2>&1";
  return std::system(command.c_str());
}

void ExpectArchiveValidates(BcfVersion version) {
  const std::string name = BcfVersionName(version);
  const fs::path dir = TempDir("validate" + name);
  BcfArchive archive{version, {SampleTopic()}};
  if (version == BcfVersion::k3_0) archive.topics[0].viewpoints[0].camera->field_of_view_deg = 38.5;
  const fs::path zip = dir / "out.bcfzip";
  ASSERT_TRUE(WriteBcfZip(archive, zip).ok());
  const auto entries = ReadBcfEntries(zip);
  ASSERT_TRUE(entries.ok()) << entries.error().message;
  const std::string topic = archive.topics[0].guid;
  ASSERT_EQ(entries->size(), 4u);  // bcf.version, markup, viewpoint, snapshot: fixed names
  for (const char* file : {"bcf.version", "markup.bcf", "viewpoint.bcfv", "snapshot.png"})
    EXPECT_TRUE(entries->count(file == std::string("bcf.version") ? file : topic + "/" + file))
        << file;
  const fs::path schemas = kBcf / name;
  for (const auto& [entry, schema] : std::vector<std::pair<std::string, std::string>>{
           {"bcf.version", "version.xsd"},
           {topic + "/markup.bcf", "markup.xsd"},
           {topic + "/viewpoint.bcfv", "visinfo.xsd"}}) {
    const fs::path file = dir / fs::path(entry).filename();
    std::ofstream(file, std::ios::binary) << entries->at(entry);
    EXPECT_EQ(Validate(file, schemas / schema), 0)
        << entry << " against " << name << "/" << schema << ":\n"
        << entries->at(entry);
  }
}

TEST(Bcf, Version21ValidatesAgainstTheSchemas) { ExpectArchiveValidates(BcfVersion::k2_1); }
TEST(Bcf, Version30ValidatesAgainstTheSchemas) { ExpectArchiveValidates(BcfVersion::k3_0); }

TEST(Bcf, TheValidationCanFail) {
  // The check above is real: a 2.1 viewpoint with a 40-degree field breaks the 2.1 schema.
  const fs::path dir = TempDir("invalid");
  BcfViewpoint v = SampleTopic().viewpoints[0];
  v.camera->field_of_view_deg = 40;
  std::ofstream(dir / "v.bcfv") << ViewpointXml(v, BcfVersion::k2_1);
  EXPECT_NE(Validate(dir / "v.bcfv", kBcf / "2.1/visinfo.xsd"), 0);
  std::ofstream(dir / "m.bcf") << MarkupXml(SampleTopic(), BcfVersion::k3_0);
  EXPECT_NE(Validate(dir / "m.bcf", kBcf / "2.1/markup.xsd"), 0);  // 3.0 markup is not 2.1
}

TEST(Bcf, WrittenTopicsReadBack) {
  for (BcfVersion version : {BcfVersion::k2_1, BcfVersion::k3_0}) {
    const fs::path zip = TempDir("roundtrip") / "x.bcfzip";
    const BcfTopic t = SampleTopic();
    ASSERT_TRUE(WriteBcfZip({version, {t}}, zip).ok());
    const Result<BcfArchive> back = ReadBcf(zip);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->version, version);
    ASSERT_EQ(back->topics.size(), 1u);
    const BcfTopic& r = back->topics[0];
    EXPECT_EQ(r.guid, t.guid);
    EXPECT_EQ(r.title, t.title);
    EXPECT_EQ(r.description, t.description);
    EXPECT_EQ(r.labels, t.labels);
    EXPECT_EQ(r.ifc_file, "duplex.ifc");
    ASSERT_EQ(r.viewpoints.size(), 1u);
    const BcfViewpoint& v = r.viewpoints[0];
    EXPECT_EQ(v.selection, t.viewpoints[0].selection);
    EXPECT_EQ(v.snapshot_png, t.viewpoints[0].snapshot_png);
    ASSERT_TRUE(v.camera.has_value());
    EXPECT_EQ(v.camera->viewpoint,
              t.viewpoints[0].camera->viewpoint);  // exact: shortest round trip
    EXPECT_NEAR((v.camera->direction - t.viewpoints[0].camera->direction).norm(), 0, 1e-15);
    EXPECT_EQ(v.camera->field_of_view_deg, 45);
    EXPECT_EQ(v.camera->aspect_ratio, version == BcfVersion::k3_0 ? 1.5 : 0.0);
  }
}

TEST(Bcf, AnotherToolsTopicReadsBack) {
  // shared/data/README.md: the BCF-XML test case "Component Selection" (iabi.BCF library).
  const Result<BcfArchive> a = ReadBcf(kBcf / "examples/2.1-component-selection");
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->version, BcfVersion::k2_1);
  ASSERT_EQ(a->topics.size(), 1u);
  const BcfTopic& t = a->topics[0];
  EXPECT_EQ(t.guid, "5ed97d64-f1be-487e-9f80-5ad19576f51a");
  EXPECT_EQ(t.title, "Component Selection");
  EXPECT_EQ(t.ifc_file, "Estructura.ifc");
  EXPECT_EQ(t.ifc_project, "3LIQL2UvjC6xkGKOQxhhVW");
  ASSERT_EQ(t.viewpoints.size(), 1u);
  const BcfViewpoint& v = t.viewpoints[0];
  EXPECT_EQ(v.guid, "817b50b5-f6b2-4e5d-8a37-b692d67cdd91");
  EXPECT_EQ(v.selection,
            (std::vector<std::string>{"1GU8BMEqHBQxVAbwRD$4Jj", "0AQJSsoeDDvwVqSNcwjy55",
                                      "3DOu_tSXP6evQgY8Ml4CtC"}));
  EXPECT_TRUE(v.snapshot_png.empty());  // left out of the shared copy
  ASSERT_TRUE(v.camera.has_value());
  EXPECT_DOUBLE_EQ(v.camera->viewpoint.x(), -17.301673889160156);
  EXPECT_DOUBLE_EQ(v.camera->viewpoint.z(), 4.595860004425049);
  EXPECT_NEAR(v.camera->direction.x(), 0.8743417263031006, 1e-6);  // normalised on reading
  EXPECT_NEAR(v.camera->up.z(), 0.9808646440505981, 1e-6);
  EXPECT_EQ(v.camera->field_of_view_deg, 60);
}

TEST(Bcf, RefusesWhatItCannotWriteAndLeavesNothing) {
  const fs::path dir = TempDir("refuse");
  BcfTopic t = SampleTopic();
  t.viewpoints[0].camera->field_of_view_deg = 38;
  Status s = WriteBcfZip({BcfVersion::k2_1, {t}}, dir / "a.bcfzip");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("45-60"), std::string::npos) << s.error().message;
  t = SampleTopic();
  t.viewpoints[0].selection = {"not-a-guid"};
  EXPECT_FALSE(WriteBcfZip({BcfVersion::k3_0, {t}}, dir / "a.bcfzip").ok());
  EXPECT_FALSE(WriteBcfZip({BcfVersion::k2_1, {}}, dir / "a.bcfzip").ok());
  s = WriteBcfZip({BcfVersion::k2_1, {SampleTopic()}}, dir / "missing-folder" / "a.bcfzip");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("missing-folder"), std::string::npos) << s.error().message;
  EXPECT_TRUE(fs::is_empty(dir));  // no temporary or half-written file anywhere
}

TEST(Bcf, DamagedArchivesGetAMessage) {
  const fs::path dir = TempDir("damaged");
  const fs::path zip = dir / "good.bcfzip";
  ASSERT_TRUE(WriteBcfZip({BcfVersion::k2_1, {SampleTopic()}}, zip).ok());
  std::ifstream in(zip, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t keep : {std::size_t{0}, std::size_t{10}, bytes.size() / 2, bytes.size() - 30}) {
    const fs::path cut = dir / ("cut" + std::to_string(keep) + ".bcfzip");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    const Result<BcfArchive> r = ReadBcf(cut);
    ASSERT_FALSE(r.ok()) << keep;
    EXPECT_NE(r.error().message.find(cut.filename().string()), std::string::npos)
        << r.error().message;
  }
  EXPECT_FALSE(ReadBcf(dir / "none.bcfzip").ok());
  const Result<BcfArchive> folder = ReadBcf(dir);  // a folder without bcf.version
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.error().message.find("bcf.version"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
