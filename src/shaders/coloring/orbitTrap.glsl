// Orbit trap (the paper's "minimum distance"): the orbit's closest approach to the origin, ch.trap, through a
// cyclic palette. The fractal fills ch.trap only because this coloring needs it (channel/trap_*).
#include <coloring/palette>
uniform float c_density; // palette cycles per unit of distance
uniform float c_offset;

vec3 coloring(Channels ch, vec2 pixel) {
  float d = ch.trap >= 0.0 ? min(ch.trap, 1.0e6) : 0.0;
  return palette(c_offset + c_density * d);
}
