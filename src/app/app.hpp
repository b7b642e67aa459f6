// The workstation window: GLFW + OpenGL 3.3 core + Dear ImGui, the frame loop in the order of
// ImGui's example_glfw_opengl3 (shared/STYLE.md, "The viewer").
#pragma once

#include "app_options.hpp"

namespace plumbline::app {

// Runs until the window closes or a script quits. Returns the process exit code: 0, or 1 when no
// window can be opened (no display).
int RunApp(const AppOptions& options);

}  // namespace plumbline::app
