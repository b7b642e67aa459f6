#version 330 core
// Lambert shading under one directional light plus ambient; both faces lit, since CAD exports do
// not agree on winding. The selected element is drawn unlit in the highlight colour, so that it
// stands out and a screenshot test can find it.
in vec3 v_normal;
in vec3 v_color;
flat in int v_element;

uniform vec3 u_light_dir_in_cad;  // towards the light, unit
uniform int u_highlight_element;  // -1: none
uniform vec3 u_highlight_color;

out vec4 frag_color;

void main() {
  if (v_element == u_highlight_element) {
    frag_color = vec4(u_highlight_color, 1.0);
    return;
  }
  float diffuse = abs(dot(normalize(v_normal), u_light_dir_in_cad));
  frag_color = vec4(v_color * (0.45 + 0.55 * diffuse), 1.0);
}
