// File > New project (issue 12 item 3): an unregistered project from the engineer's own files,
// made as `plumbline new PROJECT --model FILE --images DIR (--map PATH | --mapper colmap)` makes
// it (src/cli/cmd_new.cpp): every input checked before anything is written, COLMAP run when asked
// (its map in <project name>.colmap/ beside the project, reused when its map.json is there), the
// project saved, then opened (in the registration wizard). No GL: a job runs it, tests call it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "jobs.hpp"
#include "plumbline/inputs/colmap_mapper.hpp"
#include "project_opening.hpp"

namespace plumbline::app {

// The New project window's fields, as typed or picked.
struct NewProjectForm {
  std::string model;   // CAD model file
  std::string images;  // folder of the photos / keyframes
  std::string map;     // COLMAP folder, .msg, .json or plumbline map folder; unused with use_colmap
  bool use_colmap = false;
  std::string project;  // where to save the project
};

// Where `--mapper colmap` puts the map of `project_file`: <its folder>/<its stem>.colmap.
std::filesystem::path ColmapFolderFor(const std::filesystem::path& project_file);

// What can be said before any input is read: a field left empty, a project file that already
// exists (the CLI's --force is not offered: nothing is overwritten from the window).
Status CheckNewProjectForm(const NewProjectForm& form);

struct CreatedProject {
  ProjectOpening opening;          // the saved project, opened (kUnregistered)
  std::vector<std::string> notes;  // for the status bar: the map reused, models split, ...
};

// Checks, maps (when asked), saves and opens. Progress: "loading the model", "COLMAP extract"
// (match, map, convert: ColmapProgress' done/total), "checking images" (done/total), "saving",
// "opening". Cancel (progress.Cancel) stops COLMAP at its next poll and anything before the save;
// the Error is then "cancelled". On any error nothing is written but a finished COLMAP map
// (reused next time, as the CLI does).
Result<CreatedProject> CreateNewProject(const NewProjectForm& form, ColmapOptions colmap,
                                        JobProgress& progress);

}  // namespace plumbline::app
