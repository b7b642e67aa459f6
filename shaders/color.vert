#version 330 core
// Lines and points in the CAD frame with a colour per vertex: element edges, map points, keyframe
// frustums, the snapped-vertex marker.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec3 a_color;

uniform mat4 u_clip_from_cad;
uniform float u_point_size;

out vec3 v_color;

void main() {
  gl_Position = u_clip_from_cad * vec4(a_position, 1.0);
  gl_PointSize = u_point_size;
  v_color = a_color;
}
