// Where a project's inputs are, as stored in the file and as used: a project must survive being
// moved or shared with its inputs beside it, so inputs are stored relative to the project file's
// folder whenever the two share a folder, and absolute only when nothing but the root is shared.
#pragma once

#include <filesystem>
#include <string>

namespace plumbline {

// The string to store for `input` (a file or folder, absolute or relative to the working folder)
// in a project saved at `project_file`: relative to the project file's folder
// ("site/cad/model.glb",
// "../images") when both lie under one folder other than the filesystem root, else absolute.
// Empty stays empty.
std::string PortableInputPath(const std::filesystem::path& input,
                              const std::filesystem::path& project_file);

// A stored input path as a usable one: relative paths are relative to the project file's folder.
// Empty stays empty.
std::filesystem::path ResolveInputPath(const std::string& stored,
                                       const std::filesystem::path& project_file);

struct ProjectData;
// The project's stored inputs (site, model, images, map), read as relative to `from_file`,
// re-expressed for the project saved at `to_file` (a "save as" or a copy elsewhere): they name
// the same files from there.
void RebaseInputPaths(ProjectData& project, const std::filesystem::path& from_file,
                      const std::filesystem::path& to_file);

}  // namespace plumbline
