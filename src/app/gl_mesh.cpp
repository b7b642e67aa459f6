#include "gl_mesh.hpp"

namespace plumbline::app {

GlMesh::GlMesh() { glGenVertexArrays(1, &vao_); }

GlMesh::~GlMesh() {
  if (!buffers_.empty()) glDeleteBuffers(static_cast<GLsizei>(buffers_.size()), buffers_.data());
  glDeleteVertexArrays(1, &vao_);
}

GLuint GlMesh::Buffer(GLuint location) {
  if (buffers_.size() <= location) {
    const std::size_t old = buffers_.size();
    buffers_.resize(location + 1, 0);
    glGenBuffers(static_cast<GLsizei>(buffers_.size() - old), buffers_.data() + old);
  }
  return buffers_[location];
}

void GlMesh::SetFloats(GLuint location, int components, const std::vector<float>& data) {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, Buffer(location));
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
  count_ = static_cast<GLsizei>(data.size() / components);
  glBindVertexArray(0);
}

void GlMesh::SetInts(GLuint location, const std::vector<int>& data) {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, Buffer(location));
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(int), data.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(location);
  glVertexAttribIPointer(location, 1, GL_INT, 0, nullptr);
  count_ = static_cast<GLsizei>(data.size());
  glBindVertexArray(0);
}

void GlMesh::Clear() { count_ = 0; }

void GlMesh::Draw(GLenum primitive, GLint first, GLsizei count) const {
  if (count < 0) count = count_ - first;
  if (count <= 0 || first + count > count_) return;
  glBindVertexArray(vao_);
  glDrawArrays(primitive, first, count);
  glBindVertexArray(0);
}

}  // namespace plumbline::app
