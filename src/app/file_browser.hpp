// The small folder browser beside each path field of File > New project and of the Locate prompt
// (issue 12): std::filesystem only, no dialog library. Plain data (shared/STYLE.md, "The viewer"):
// the panel draws a FileBrowser and calls these functions through the Controller; the tests read
// it from the state dump.
//
// Listing: ".." (unless at the root), then the folders, then the files the field takes, each
// sorted by name (case-insensitive); hidden (dot) entries are left out. A click enters a folder or
// selects a file; a double-click or Choose picks.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace plumbline::app {

// The path field a browser fills.
// kOpen: File > Open... (a project, or BCF read back: a .bcfzip or a folder holding bcf.version).
enum class BrowseField { kModel, kImages, kMap, kProject, kLocateModel, kLocateImages, kOpen };
const char* BrowseFieldName(
    BrowseField field);  // "model", "images", "map", "project", "locate_model", ...
std::optional<BrowseField> BrowseFieldFromName(const std::string& name);

// The file extensions listed for a field (lower case, with the dot): CAD models
// .ifc .glb .gltf .obj .fbx .dae .ply; maps .msg .json (and folders); images .jpg .jpeg .png .tif
// .tiff (listed to show what the folder holds; the folder is what is picked); projects .plumbline;
// File > Open .plumbline and .bcfzip.
const std::vector<std::string>& FieldExtensions(BrowseField field);
// Whether Choose picks the folder shown (images, map, locate images) rather than a file.
bool FieldTakesFolder(BrowseField field);

struct BrowserEntry {
  std::string name;  // ".." for the parent
  bool folder = false;
  bool pickable = false;  // a file the field takes (image files are listed, not picked)
};

struct FileBrowser {
  bool open = false;
  BrowseField field = BrowseField::kModel;
  std::string folder;  // absolute, the one listed
  std::vector<BrowserEntry> entries;
  std::string selected;  // a pickable file in `folder` clicked once; empty = none
  std::string note;      // what the folder is, for the field ("COLMAP model (text)", "20 images")
  std::string error;     // why the folder could not be listed; shown in the browser
  // The panel's double-click check: a double-click counts only on the entry its first click hit
  // (a click on a folder lists another folder under the mouse before the second click).
  std::string last_clicked;
};

// Opens the browser for `field` at `start`: a folder, or a file (its folder, the file selected);
// a path that does not exist starts at its nearest existing parent; empty starts at the working
// folder.
void OpenBrowser(FileBrowser& browser, BrowseField field, const std::string& start);
// Lists `folder` (made absolute) for the browser's field. An unreadable or missing folder is
// browser.error, with only ".." listed.
void BrowseTo(FileBrowser& browser, const std::filesystem::path& folder);
// A click on an entry: ".." or a folder is entered, a pickable file selected. Unknown names are
// ignored (false).
bool BrowserClick(FileBrowser& browser, const std::string& name);
// A double-click: a pickable file is picked (its path); a folder is entered (nullopt).
std::optional<std::string> BrowserDoubleClick(FileBrowser& browser, const std::string& name);
// Choose: the selected file; else, for a field that takes folders, the folder shown; for the
// project field, the folder shown with `project_name` (the field's current file name, or
// "project.plumbline"); for File > Open, a BCF folder shown (it holds bcf.version). nullopt when
// nothing can be picked (a model field with no file selected).
std::optional<std::string> BrowserChoose(const FileBrowser& browser,
                                         const std::string& project_name = "");

}  // namespace plumbline::app
