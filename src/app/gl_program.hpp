// A linked GLSL program from two files in shaders/. Errors name the file and carry the driver's
// log. Include <epoxy/gl.h> first (this header does).
#pragma once

#include <epoxy/gl.h>

#include <filesystem>
#include <memory>

#include <glm/glm.hpp>

#include "plumbline/util/result.hpp"

namespace plumbline::app {

class GlProgram {
 public:
  static Result<std::unique_ptr<GlProgram>> FromFiles(const std::filesystem::path& vertex,
                                                      const std::filesystem::path& fragment);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void Use() const { glUseProgram(id_); }
  void Set(const char* name, const glm::mat4& m) const;
  void Set(const char* name, const glm::vec3& v) const;
  void Set(const char* name, const glm::vec4& v) const;
  void Set(const char* name, float v) const;
  void Set(const char* name, int v) const;

 private:
  explicit GlProgram(GLuint id) : id_(id) {}
  GLuint id_ = 0;
};

}  // namespace plumbline::app
