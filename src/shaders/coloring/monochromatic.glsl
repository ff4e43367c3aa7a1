// Monochromatic: shades then tints of one color by iteration fraction (black -> color -> white);
// bounded pixels take the interior color.
#include <coloring/fraction>
uniform vec3 c_color;
uniform vec3 c_interior;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.count >= 0.0)) return c_interior;
  float t = iterationFraction(ch);
  return t < 0.5 ? mix(vec3(0.0), c_color, 2.0 * t) : mix(c_color, vec3(1.0), 2.0 * t - 1.0);
}
