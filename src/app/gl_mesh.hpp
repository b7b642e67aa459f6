// Vertex buffers behind one vertex array object: float or integer attributes at fixed locations,
// all with the same vertex count, drawn as triangles, lines or points.
#pragma once

#include <epoxy/gl.h>

#include <vector>

namespace plumbline::app {

class GlMesh {
 public:
  GlMesh();
  ~GlMesh();
  GlMesh(const GlMesh&) = delete;
  GlMesh& operator=(const GlMesh&) = delete;

  // Replaces the attribute at `location`; `components` floats (or one int) per vertex. The vertex
  // count is taken from the first attribute set after Clear.
  void SetFloats(GLuint location, int components, const std::vector<float>& data);
  void SetInts(GLuint location, const std::vector<int>& data);
  void Clear();
  // Vertices [first, first + count); count < 0: to the end.
  void Draw(GLenum primitive, GLint first = 0, GLsizei count = -1) const;
  GLsizei vertex_count() const { return count_; }

 private:
  GLuint Buffer(GLuint location);
  GLuint vao_ = 0;
  std::vector<GLuint> buffers_;  // by location
  GLsizei count_ = 0;
};

}  // namespace plumbline::app
