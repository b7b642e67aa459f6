// Where the GLSL files are found at run time, first match wins: $PLUMBLINE_SHADER_DIR, shaders/
// next to the executable, the source tree's shaders/ (compiled in).
#pragma once

#include <filesystem>
#include <string>

namespace plumbline::app {

// Empty when none of them holds mesh.vert; *tried lists the folders looked at, for the message.
std::filesystem::path FindShaderDir(std::string* tried);

}  // namespace plumbline::app
