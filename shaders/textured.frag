#version 330 core
// Unlit: the atlas already holds what the cameras saw, shading included. Bilinear lookup, as the
// texture module's CPU renderer does (texture_eval.hpp), so that the GUI test can compare them.
in vec2 v_uv;

uniform sampler2D u_atlas;

out vec4 frag_color;

void main() { frag_color = vec4(texture(u_atlas, v_uv).rgb, 1.0); }
