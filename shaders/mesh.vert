#version 330 core
// The CAD model: flat-shaded triangles, CAD frame, each tagged with its element index.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in int a_element;

uniform mat4 u_clip_from_cad;

out vec3 v_normal;
out vec3 v_color;
flat out int v_element;

void main() {
  gl_Position = u_clip_from_cad * vec4(a_position, 1.0);
  v_normal = a_normal;
  v_color = a_color;
  v_element = a_element;
}
