// Albedo (sRGB) at a hit: the palette by the orbit trap (C_COLOR_BY 0) or by the escape iteration over the
// cap (1), or one solid color (2).
#include <raymarch/hit>
uniform float c_density;
uniform float c_offset;
uniform vec3 c_baseColor;
uniform float c_iterations;

vec3 surfaceColor(RayHit hit) {
#if C_COLOR_BY == 0
  return palette(c_offset + c_density * hit.orbit.trap);
#elif C_COLOR_BY == 1
  return palette(c_offset + c_density * hit.orbit.iterations / c_iterations);
#else
  return c_baseColor;
#endif
}
