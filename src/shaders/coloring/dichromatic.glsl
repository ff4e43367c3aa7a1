// Dichromatic: blends two colors by iteration fraction; bounded pixels take the interior color.
#include <coloring/fraction>
uniform vec3 c_from;
uniform vec3 c_to;
uniform vec3 c_interior;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.count >= 0.0)) return c_interior;
  return mix(c_from, c_to, iterationFraction(ch));
}
