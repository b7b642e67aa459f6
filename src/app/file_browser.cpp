#include "file_browser.hpp"

#include <algorithm>
#include <cctype>

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool Listed(BrowseField field, const fs::path& file) {
  const std::vector<std::string>& ext = FieldExtensions(field);
  return std::find(ext.begin(), ext.end(), Lower(file.extension().string())) != ext.end();
}

bool IsImagesField(BrowseField f) {
  return f == BrowseField::kImages || f == BrowseField::kLocateImages;
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// What a folder is to the field: a map's kind, or how many images it holds.
std::string FolderNote(BrowseField field, const fs::path& folder,
                       const std::vector<BrowserEntry>& entries) {
  if (field == BrowseField::kMap) {
    if (Exists(folder / "map.json")) return "a plumbline map folder (map.json): Choose takes it";
    if (Exists(folder / "cameras.txt") && Exists(folder / "images.txt") &&
        Exists(folder / "points3D.txt"))
      return "a COLMAP model (text): Choose takes it";
    if (Exists(folder / "cameras.bin") && Exists(folder / "images.bin") &&
        Exists(folder / "points3D.bin"))
      return "a COLMAP model (binary): Choose takes it";
    return {};
  }
  if (field == BrowseField::kOpen)
    return Exists(folder / "bcf.version") ? "a BCF folder (bcf.version): Choose opens it" : "";
  if (IsImagesField(field)) {
    const auto n = std::count_if(entries.begin(), entries.end(),
                                 [](const BrowserEntry& e) { return !e.folder; });
    return std::to_string(n) + (n == 1 ? " image" : " images") + " here";
  }
  return {};
}

}  // namespace

const char* BrowseFieldName(BrowseField f) {
  switch (f) {
    case BrowseField::kModel:
      return "model";
    case BrowseField::kImages:
      return "images";
    case BrowseField::kMap:
      return "map";
    case BrowseField::kProject:
      return "project";
    case BrowseField::kLocateModel:
      return "locate_model";
    case BrowseField::kLocateImages:
      return "locate_images";
    case BrowseField::kOpen:
      return "open";
  }
  return "?";
}

std::optional<BrowseField> BrowseFieldFromName(const std::string& name) {
  for (BrowseField f :
       {BrowseField::kModel, BrowseField::kImages, BrowseField::kMap, BrowseField::kProject,
        BrowseField::kLocateModel, BrowseField::kLocateImages, BrowseField::kOpen})
    if (name == BrowseFieldName(f)) return f;
  return std::nullopt;
}

const std::vector<std::string>& FieldExtensions(BrowseField f) {
  static const std::vector<std::string> kModels = {".ifc", ".glb", ".gltf", ".obj",
                                                   ".fbx", ".dae", ".ply"};
  static const std::vector<std::string> kMaps = {".msg", ".json"};
  static const std::vector<std::string> kImages = {".jpg", ".jpeg", ".png", ".tif", ".tiff"};
  static const std::vector<std::string> kProjects = {".plumbline"};
  static const std::vector<std::string> kOpenable = {".plumbline", ".bcfzip"};
  switch (f) {
    case BrowseField::kModel:
    case BrowseField::kLocateModel:
      return kModels;
    case BrowseField::kMap:
      return kMaps;
    case BrowseField::kImages:
    case BrowseField::kLocateImages:
      return kImages;
    case BrowseField::kProject:
      return kProjects;
    case BrowseField::kOpen:
      return kOpenable;
  }
  return kModels;
}

bool FieldTakesFolder(BrowseField f) { return f == BrowseField::kMap || IsImagesField(f); }

void OpenBrowser(FileBrowser& b, BrowseField field, const std::string& start) {
  b = FileBrowser{};
  b.open = true;
  b.field = field;
  std::error_code ec;
  fs::path at = start.empty() ? fs::current_path(ec) : fs::absolute(start, ec).lexically_normal();
  std::string select;
  if (!start.empty() && !fs::is_directory(at, ec)) {
    if (Exists(at)) select = at.filename().string();
    // A path that is not there yet (or a file): its nearest existing folder.
    do {
      at = at.parent_path();
    } while (!at.empty() && at != at.root_path() && !fs::is_directory(at, ec));
    if (at.empty()) at = fs::current_path(ec);
  }
  BrowseTo(b, at);
  if (!select.empty()) BrowserClick(b, select);
}

void BrowseTo(FileBrowser& b, const fs::path& folder) {
  std::error_code ec;
  fs::path at = fs::absolute(folder, ec).lexically_normal();
  if (!at.has_filename() && at != at.root_path()) at = at.parent_path();  // "dir/" -> "dir"
  b.folder = at.string();
  b.entries.clear();
  b.selected.clear();
  b.note.clear();
  b.error.clear();
  if (at != at.root_path()) b.entries.push_back({"..", true, false});
  std::vector<BrowserEntry> folders, files;
  if (!fs::is_directory(at, ec)) {
    b.error = b.folder + (Exists(at) ? ": not a folder" : ": no such folder");
    return;
  }
  fs::directory_iterator it(at, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    b.error = b.folder + ": cannot list the folder: " + ec.message();
    return;
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) {
      b.error = b.folder + ": cannot list the whole folder: " + ec.message();
      break;
    }
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec)) {
      folders.push_back({name, true, false});
    } else if (Listed(b.field, it->path())) {
      files.push_back({name, false, !IsImagesField(b.field)});
    }
  }
  auto by_name = [](const BrowserEntry& a, const BrowserEntry& z) {
    const std::string la = Lower(a.name), lz = Lower(z.name);
    return la != lz ? la < lz : a.name < z.name;
  };
  std::sort(folders.begin(), folders.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  b.entries.insert(b.entries.end(), folders.begin(), folders.end());
  b.entries.insert(b.entries.end(), files.begin(), files.end());
  b.note = FolderNote(b.field, at, files);
}

bool BrowserClick(FileBrowser& b, const std::string& name) {
  const auto it = std::find_if(b.entries.begin(), b.entries.end(),
                               [&](const BrowserEntry& e) { return e.name == name; });
  if (it == b.entries.end()) return false;
  if (it->folder) {
    const fs::path here(b.folder);
    BrowseTo(b, name == ".." ? here.parent_path() : here / name);
  } else if (it->pickable) {
    b.selected = name;
  }
  return true;
}

std::optional<std::string> BrowserDoubleClick(FileBrowser& b, const std::string& name) {
  const auto it = std::find_if(b.entries.begin(), b.entries.end(),
                               [&](const BrowserEntry& e) { return e.name == name; });
  if (it == b.entries.end()) return std::nullopt;
  if (it->folder || !it->pickable) {
    BrowserClick(b, name);
    return std::nullopt;
  }
  b.selected = name;
  return (fs::path(b.folder) / name).string();
}

std::optional<std::string> BrowserChoose(const FileBrowser& b, const std::string& project_name) {
  if (!b.error.empty()) return std::nullopt;
  if (!b.selected.empty()) return (fs::path(b.folder) / b.selected).string();
  if (FieldTakesFolder(b.field)) return b.folder;
  if (b.field == BrowseField::kOpen && Exists(fs::path(b.folder) / "bcf.version")) return b.folder;
  if (b.field == BrowseField::kProject) {
    std::string name = fs::path(project_name).filename().string();
    if (name.empty()) name = "project.plumbline";
    return (fs::path(b.folder) / name).string();
  }
  return std::nullopt;
}

}  // namespace plumbline::app
