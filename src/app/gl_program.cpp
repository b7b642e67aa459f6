#include "gl_program.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include <glm/gtc/type_ptr.hpp>

namespace plumbline::app {
namespace {

Result<std::string> ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot read the shader (set PLUMBLINE_SHADER_DIR?)"};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// 0 on failure, with the compiler's log in *why.
GLuint Compile(GLenum kind, const std::string& source, std::string* why) {
  const GLuint shader = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return shader;
  char log[4096] = {};
  glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
  *why = log;
  glDeleteShader(shader);
  return 0;
}

}  // namespace

Result<std::unique_ptr<GlProgram>> GlProgram::FromFiles(const std::filesystem::path& vertex,
                                                        const std::filesystem::path& fragment) {
  Result<std::string> vs = ReadText(vertex);
  if (!vs.ok()) return vs.error();
  Result<std::string> fs = ReadText(fragment);
  if (!fs.ok()) return fs.error();
  std::string why;
  const GLuint v = Compile(GL_VERTEX_SHADER, *vs, &why);
  if (!v) return Error{vertex.string() + ": does not compile: " + why};
  const GLuint f = Compile(GL_FRAGMENT_SHADER, *fs, &why);
  if (!f) {
    glDeleteShader(v);
    return Error{fragment.string() + ": does not compile: " + why};
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    return Error{vertex.string() + " + " + fragment.filename().string() + ": do not link: " + log};
  }
  return std::unique_ptr<GlProgram>(new GlProgram(program));
}

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

void GlProgram::Set(const char* name, const glm::mat4& m) const {
  glUniformMatrix4fv(glGetUniformLocation(id_, name), 1, GL_FALSE, glm::value_ptr(m));
}
void GlProgram::Set(const char* name, const glm::vec3& v) const {
  glUniform3fv(glGetUniformLocation(id_, name), 1, glm::value_ptr(v));
}
void GlProgram::Set(const char* name, const glm::vec4& v) const {
  glUniform4fv(glGetUniformLocation(id_, name), 1, glm::value_ptr(v));
}
void GlProgram::Set(const char* name, float v) const {
  glUniform1f(glGetUniformLocation(id_, name), v);
}
void GlProgram::Set(const char* name, int v) const {
  glUniform1i(glGetUniformLocation(id_, name), v);
}

}  // namespace plumbline::app
