// The default framebuffer -> PNG (plumbline-app --screenshot, the screenshot script command).
#pragma once

#include <filesystem>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

// Reads the back buffer just rendered (call before the swap); writes an 8-bit RGB PNG with the
// window's top row first. Errors name the file.
Status SaveFramebufferPng(int width, int height, const std::filesystem::path& file);

}  // namespace plumbline::app
