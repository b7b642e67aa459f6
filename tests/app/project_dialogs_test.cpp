// The window-free parts of File > New project and Locate (issue 12 item 3): the recent-projects
// file (missing or broken = empty, newest first, at most eight, missing projects flagged), the
// folder browser's listing (".." then folders then the field's files, sorted, hidden ones left
// out; an unlistable folder is a message) and what its clicks and Choose pick, and the new script
// commands' parsing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "file_browser.hpp"
#include "recent_projects.hpp"
#include "script.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

class TempFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name =
        "plumbline-dialogs-test-";  // appended piecewise: GCC 12 warns falsely (-Wrestrict)
    name += std::to_string(::getpid());
    name += "-";
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Touch(const fs::path& p) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "x";
  }
  std::vector<std::string> Names(const FileBrowser& b) {
    std::vector<std::string> out;
    for (const BrowserEntry& e : b.entries) out.push_back(e.name);
    return out;
  }
  fs::path dir_;
};

using AppRecentProjects = TempFolder;

TEST_F(AppRecentProjects, MissingOrBrokenFileIsAnEmptyList) {
  EXPECT_TRUE(LoadRecentProjects(dir_ / "none.json").empty());
  std::ofstream(dir_ / "broken.json") << "{ not json";
  EXPECT_TRUE(LoadRecentProjects(dir_ / "broken.json").empty());
  std::ofstream(dir_ / "other.json") << R"({"format": "something-else", "projects": ["/a"]})";
  EXPECT_TRUE(LoadRecentProjects(dir_ / "other.json").empty());
  std::ofstream(dir_ / "wrong.json") << R"({"format": "plumbline-recent", "projects": 7})";
  EXPECT_TRUE(LoadRecentProjects(dir_ / "wrong.json").empty());
  EXPECT_TRUE(LoadRecentProjects("").empty());
}

TEST_F(AppRecentProjects, NewestFirstAtMostEightMissingFlaggedAndKeptAcrossLoads) {
  std::vector<RecentProject> list;
  for (int i = 0; i < 10; ++i) {
    std::string name = "p";  // appended piecewise: GCC 12 warns falsely (-Wrestrict)
    name += std::to_string(i);
    name += ".plumbline";
    const fs::path p = dir_ / name;
    Touch(p);
    AddRecentProject(list, p);
  }
  AddRecentProject(list, dir_ / "p5.plumbline");  // again: moves to the front, not twice
  ASSERT_EQ(list.size(), static_cast<std::size_t>(kMaxRecentProjects));
  EXPECT_EQ(list[0].path, (dir_ / "p5.plumbline").string());
  EXPECT_EQ(list[1].path, (dir_ / "p9.plumbline").string());
  EXPECT_EQ(list[7].path, (dir_ / "p2.plumbline").string());  // p0 and p1 fell off
  fs::remove(dir_ / "p9.plumbline");
  const fs::path file = dir_ / "config" / "plumbline" / "recent.json";
  ASSERT_TRUE(SaveRecentProjects(list, file).ok());
  const std::vector<RecentProject> back = LoadRecentProjects(file);
  ASSERT_EQ(back.size(), list.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i].path, list[i].path);
  EXPECT_TRUE(back[0].exists);
  EXPECT_FALSE(back[1].exists);  // p9 was deleted
  // A relative path is kept absolute.
  std::vector<RecentProject> rel;
  AddRecentProject(rel, "some/rel.plumbline");
  EXPECT_TRUE(fs::path(rel[0].path).is_absolute());
  EXPECT_FALSE(rel[0].exists);
}

TEST_F(AppRecentProjects, FileFollowsXdgConfigHomeThenHome) {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const std::string saved = xdg ? xdg : "";
  ::setenv("XDG_CONFIG_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(RecentProjectsFile(), fs::path("/tmp/xdg-test/plumbline/recent.json"));
  ::unsetenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (home) {
    EXPECT_EQ(RecentProjectsFile(), fs::path(home) / ".config/plumbline/recent.json");
  }
  if (xdg) ::setenv("XDG_CONFIG_HOME", saved.c_str(), 1);
}

using AppBrowser = TempFolder;

TEST_F(AppBrowser, ListsParentThenFoldersThenTheFieldsFilesSorted) {
  for (const char* f : {"b_dir", "A_dir", "colmap", ".hidden_dir"})
    fs::create_directories(dir_ / f);
  for (const char* f : {"z.glb", "a.IFC", "m.obj", "notes.txt", "map.msg", "x.json", ".hidden.glb",
                        "photo.JPG", "site.plumbline", "B.ply"})
    Touch(dir_ / f);
  FileBrowser b;
  OpenBrowser(b, BrowseField::kModel, dir_.string());
  EXPECT_TRUE(b.open);
  EXPECT_EQ(b.folder, dir_.string());
  EXPECT_TRUE(b.error.empty()) << b.error;
  EXPECT_EQ(Names(b), (std::vector<std::string>{"..", "A_dir", "b_dir", "colmap", "a.IFC", "B.ply",
                                                "m.obj", "z.glb"}));
  EXPECT_TRUE(b.entries[1].folder);
  EXPECT_FALSE(b.entries[4].folder);
  EXPECT_TRUE(b.entries[4].pickable);
  OpenBrowser(b, BrowseField::kMap, dir_.string());
  EXPECT_EQ(Names(b),
            (std::vector<std::string>{"..", "A_dir", "b_dir", "colmap", "map.msg", "x.json"}));
  OpenBrowser(b, BrowseField::kImages, dir_.string());
  EXPECT_EQ(Names(b), (std::vector<std::string>{"..", "A_dir", "b_dir", "colmap", "photo.JPG"}));
  EXPECT_FALSE(b.entries.back().pickable);  // shown, not picked: the folder is
  EXPECT_EQ(b.note, "1 image here");
  OpenBrowser(b, BrowseField::kProject, dir_.string());
  EXPECT_EQ(Names(b),
            (std::vector<std::string>{"..", "A_dir", "b_dir", "colmap", "site.plumbline"}));
  OpenBrowser(b, BrowseField::kModel, "/");
  ASSERT_FALSE(b.entries.empty());
  EXPECT_NE(b.entries[0].name, "..");  // nothing above the root
}

TEST_F(AppBrowser, ClicksEnterFoldersSelectFilesAndChoosePicks) {
  fs::create_directories(dir_ / "cad");
  Touch(dir_ / "cad" / "model.glb");
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"})
    Touch(dir_ / "map" / "colmap" / f);
  FileBrowser b;
  OpenBrowser(b, BrowseField::kModel, dir_.string());
  EXPECT_FALSE(BrowserChoose(b).has_value());  // a model field needs a file
  EXPECT_TRUE(BrowserClick(b, "cad"));
  EXPECT_EQ(b.folder, (dir_ / "cad").string());
  EXPECT_FALSE(BrowserClick(b, "nothing-of-that-name"));
  EXPECT_TRUE(BrowserClick(b, "model.glb"));
  EXPECT_EQ(b.selected, "model.glb");
  EXPECT_EQ(BrowserChoose(b), (dir_ / "cad" / "model.glb").string());
  EXPECT_TRUE(BrowserClick(b, ".."));
  EXPECT_EQ(b.folder, dir_.string());
  EXPECT_TRUE(b.selected.empty());
  // A double-click on a folder enters it; on a file picks it.
  EXPECT_FALSE(BrowserDoubleClick(b, "cad").has_value());
  EXPECT_EQ(BrowserDoubleClick(b, "model.glb"), (dir_ / "cad" / "model.glb").string());
  // Starting at a file: its folder, the file selected; at a path not there yet: the nearest folder.
  OpenBrowser(b, BrowseField::kModel, (dir_ / "cad" / "model.glb").string());
  EXPECT_EQ(b.folder, (dir_ / "cad").string());
  EXPECT_EQ(b.selected, "model.glb");
  OpenBrowser(b, BrowseField::kModel, (dir_ / "cad" / "gone" / "deeper" / "x.ifc").string());
  EXPECT_EQ(b.folder, (dir_ / "cad").string());
  EXPECT_TRUE(b.selected.empty());
  // Folder fields pick the folder shown; the map field says when it is a COLMAP model.
  OpenBrowser(b, BrowseField::kMap, (dir_ / "map").string());
  EXPECT_TRUE(b.note.empty());
  BrowserClick(b, "colmap");
  EXPECT_NE(b.note.find("COLMAP model (text)"), std::string::npos) << b.note;
  EXPECT_EQ(BrowserChoose(b), (dir_ / "map" / "colmap").string());
  OpenBrowser(b, BrowseField::kImages, dir_.string());
  EXPECT_EQ(BrowserChoose(b), dir_.string());
  // The project field: the folder shown and the name the field has.
  OpenBrowser(b, BrowseField::kProject, (dir_ / "cad").string());
  EXPECT_EQ(BrowserChoose(b, "/elsewhere/site.plumbline"),
            (dir_ / "cad" / "site.plumbline").string());
  EXPECT_EQ(BrowserChoose(b, ""), (dir_ / "cad" / "project.plumbline").string());
}

TEST_F(AppBrowser, AFolderThatCannotBeListedIsAMessage) {
  FileBrowser b;
  b.field = BrowseField::kModel;
  BrowseTo(b, dir_ / "not-there");
  EXPECT_NE(b.error.find("no such folder"), std::string::npos) << b.error;
  EXPECT_NE(b.error.find("not-there"), std::string::npos) << b.error;
  EXPECT_EQ(Names(b), std::vector<std::string>{".."});  // the way back out
  EXPECT_FALSE(BrowserChoose(b).has_value());
  Touch(dir_ / "file.glb");
  BrowseTo(b, dir_ / "file.glb");
  EXPECT_NE(b.error.find("not a folder"), std::string::npos) << b.error;
  EXPECT_TRUE(BrowserClick(b, ".."));
  EXPECT_TRUE(b.error.empty());
  EXPECT_EQ(b.folder, dir_.string());
}

TEST(AppBrowseFieldNames, RoundTrip) {
  for (BrowseField f :
       {BrowseField::kModel, BrowseField::kImages, BrowseField::kMap, BrowseField::kProject,
        BrowseField::kLocateModel, BrowseField::kLocateImages})
    EXPECT_EQ(BrowseFieldFromName(BrowseFieldName(f)), f);
  EXPECT_FALSE(BrowseFieldFromName("models").has_value());
}

TEST(ScriptProject, ParsesTheCommands) {
  const Result<std::vector<ScriptCommand>> r = ParseScript(
      "file_new\n"
      "new_project /a/model.glb /a/images /a/map/colmap /b/p.plumbline\n"
      "new_project m.ifc imgs colmap 123.plumbline\n"
      "new_project_cancel\n"
      "browse model /a\n"
      "browse images\n"
      "browse_click a folder with spaces\n"
      "browse_double model.glb\n"
      "browse_choose\n"
      "relink model /c/model.glb\n"
      "save_clicks /b/clicks.json\n"
      "save_clicks\n"
      "open_recent 2\n",
      "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 13u);
  EXPECT_EQ((*r)[1].args, (std::vector<std::string>{"/a/model.glb", "/a/images", "/a/map/colmap",
                                                    "/b/p.plumbline"}));
  EXPECT_EQ((*r)[2].args[3], "123.plumbline");
  EXPECT_EQ((*r)[4].args, (std::vector<std::string>{"model", "/a"}));
  EXPECT_EQ((*r)[6].args, std::vector<std::string>{"a folder with spaces"});
  EXPECT_EQ((*r)[9].args, (std::vector<std::string>{"model", "/c/model.glb"}));
  EXPECT_TRUE((*r)[11].args.empty());
  EXPECT_EQ((*r)[12].numbers, std::vector<double>{2});
}

TEST(ScriptProject, NonsenseFailsNamingTheLine) {
  auto error = [](const std::string& text) {
    const Result<std::vector<ScriptCommand>> r = ParseScript(text, "s.txt");
    return r.ok() ? std::string() : r.error().message;
  };
  EXPECT_NE(error("wait_frames 1\nnew_project a b c\n").find("s.txt:2:"), std::string::npos);
  EXPECT_NE(error("browse models /a\n").find("field 'models'"), std::string::npos);
  EXPECT_NE(error("browse\n").find("s.txt:1:"), std::string::npos);
  EXPECT_NE(error("relink map /a\n").find("not model or images"), std::string::npos);
  EXPECT_NE(error("relink model\n").find("s.txt:1:"), std::string::npos);
  EXPECT_NE(error("open_recent -1\n").find("whole number"), std::string::npos);
  EXPECT_NE(error("open_recent 1.5\n").find("whole number"), std::string::npos);
  EXPECT_NE(error("browse_click\n").find("needs an argument"), std::string::npos);
}

}  // namespace
}  // namespace plumbline::app
