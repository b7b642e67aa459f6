#include "gl_readback.hpp"

#include <epoxy/gl.h>

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plumbline::app {

Status SaveFramebufferPng(int width, int height, const std::filesystem::path& file) {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  if (glGetError() != GL_NO_ERROR) return Error{file.string() + ": reading the framebuffer failed"};
  // OpenGL's rows go bottom to top; PNG's top to bottom.
  cv::Mat bottom_up(height, width, CV_8UC3, rgb.data());
  cv::Mat bgr;
  cv::flip(bottom_up, bgr, 0);
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  try {
    if (!cv::imwrite(file.string(), bgr)) return Error{file.string() + ": cannot write the PNG"};
  } catch (const cv::Exception& e) {
    return Error{file.string() + ": cannot write the PNG: " + e.what()};
  }
  return Ok{};
}

}  // namespace plumbline::app
