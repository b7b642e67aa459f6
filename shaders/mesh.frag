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
// The inspection region (src/app/region_mask.hpp): element e is in it when texel
// (e % 1024, e / 1024) is set; its elements are tinted.
uniform sampler2D u_region_mask;
uniform int u_region_elements;  // elements the mask covers
uniform vec3 u_region_tint;
// The windows' deviation colours after Inspect all (src/app/element_colors.hpp): texel
// (e % 1024, e / 1024) with alpha 1 replaces element e's colour.
uniform sampler2D u_element_colors;
uniform int u_colored_elements;  // elements the texture covers; 0: none coloured

out vec4 frag_color;

void main() {
  if (v_element == u_highlight_element) {
    frag_color = vec4(u_highlight_color, 1.0);
    return;
  }
  float diffuse = abs(dot(normalize(v_normal), u_light_dir_in_cad));
  vec3 color = v_color;
  if (v_element >= 0 && v_element < u_colored_elements) {
    vec4 deviation = texelFetch(u_element_colors, ivec2(v_element % 1024, v_element / 1024), 0);
    if (deviation.a > 0.5) color = deviation.rgb;
  }
  if (v_element >= 0 && v_element < u_region_elements &&
      texelFetch(u_region_mask, ivec2(v_element % 1024, v_element / 1024), 0).r > 0.5)
    color = mix(color, u_region_tint, 0.65);
  frag_color = vec4(color * (0.45 + 0.55 * diffuse), 1.0);
}
