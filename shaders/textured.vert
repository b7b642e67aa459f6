#version 330 core
// The textured as-built model (issue 7): the region's planes as quads in the CAD frame with
// texture coordinates into the atlas (origin at its top-left, v down: the atlas' first row is
// uploaded as t = 0).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;

uniform mat4 u_clip_from_cad;

out vec2 v_uv;

void main() {
  gl_Position = u_clip_from_cad * vec4(a_position, 1.0);
  v_uv = a_uv;
}
