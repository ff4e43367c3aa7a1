// Trichromatic: first -> second color over the lower half of the iteration fraction, second -> third over
// the upper half; bounded pixels take the interior color.
#include <coloring/fraction>
uniform vec3 c_first;
uniform vec3 c_second;
uniform vec3 c_third;
uniform vec3 c_interior;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.count >= 0.0)) return c_interior;
  float t = iterationFraction(ch);
  return t < 0.5 ? mix(c_first, c_second, 2.0 * t) : mix(c_second, c_third, 2.0 * t - 1.0);
}
