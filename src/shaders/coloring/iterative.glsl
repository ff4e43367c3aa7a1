// Iterative (the paper's §5.1): the color times the iteration fraction; "inkblot" keeps only 0 or 1
// (escaped black, bounded the full color), a Rorschach-like silhouette.
#include <coloring/fraction>
uniform vec3 c_color;
uniform int c_inkblot; // 1: two-tone silhouette

vec3 coloring(Channels ch, vec2 pixel) {
  float t = c_inkblot == 1 ? (ch.count >= 0.0 ? 0.0 : 1.0) : iterationFraction(ch);
  return c_color * t;
}
