// The AppState's part for making and finding projects (issue 12 item 3): the New project window,
// the Locate prompt of a project whose inputs moved, the folder browser both use, and the recent
// projects. Plain data; the Controller's actions change it (controller_project.cpp), the panels
// draw it (panel_new_project.cpp, panel_locate.cpp, panel_browser.cpp).
#pragma once

#include <string>
#include <vector>

#include "file_browser.hpp"
#include "new_project.hpp"
#include "recent_projects.hpp"

namespace plumbline::app {

struct NewProjectDialog {
  bool open = false;
  NewProjectForm form;
  // The Create run, from its JobProgress: stage and done/total ("COLMAP extract 3/8").
  bool creating = false;
  bool cancelling = false;
  std::string stage;
  int done = 0, total = 0;
  double seconds = 0;
  std::string error;  // the last failure, also in the red banner; cleared by the next Create
};

// A project that did not open because an input is not where it says (MissingInputs).
struct LocatePrompt {
  bool open = false;
  std::string project;  // the project file
  std::string flight;   // the flight that was asked for, whose inputs are missing
  std::vector<MissingInput> missing;
  bool relinking = false;
  std::string error;  // why the last chosen input was refused (also in the red banner)
};

struct ProjectDialogs {
  NewProjectDialog new_project;
  LocatePrompt locate;
  FileBrowser browser;  // for one field of the New project window or of the Locate prompt
  std::vector<RecentProject> recent;
  std::string recent_file;  // where the list is kept; empty = not kept
};

}  // namespace plumbline::app
