// Command line of plumbline-app:
//   plumbline-app [PROJECT] [--script FILE] [--screenshot PATH] [--dump-state PATH] [--size WxH]
//                 [--no-vsync] [--register SITE_DIR] [--point-budget N]
#pragma once

#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

struct AppOptions {
  std::string project;              // opened at start when not empty
  std::string register_site;        // a site folder opened in the registration wizard at start
  std::string script;               // input events to play (docs/workstation.md, "Scripts")
  std::string screenshot;           // PNG of the last frame, written at the end
  std::string dump_state;           // JSON of the app state, written at the end
  int width = 1600, height = 1000;  // window size, screen pixels
  bool vsync = true;
  // Map points drawn at most, a uniform subsample of them (Layers::point_budget); 0: every point.
  int point_budget = 100000;
  // The 3D view drawn at half resolution while its camera moves (Layers::motion_divisor 2);
  // --full-resolution keeps every frame at full resolution.
  bool full_resolution = false;
  bool help = false;
};

// Errors name the argument that is wrong.
Result<AppOptions> ParseAppOptions(const std::vector<std::string>& args);
const char* AppUsage();

}  // namespace plumbline::app
