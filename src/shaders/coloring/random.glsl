// Random (the paper's §5.1 television static): a color per pixel, or per iteration count, from an integer
// hash; bounded pixels take the interior color.
#include <coloring/pcg>
uniform int c_seed;
uniform int c_byCount;   // 1: one color per iteration count (random bands) instead of per pixel
uniform int c_grayscale; // 1: gray levels only
uniform vec3 c_interior;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.count >= 0.0)) return c_interior;
  uint seed = uint(c_seed);
  uint h = c_byCount == 1 ? pcg(uint(ch.count) + pcg(seed)) : pixelHash(uvec2(pixel), seed);
  if (c_grayscale == 1) return vec3(float(h & 255u) / 255.0);
  return vec3(float((h >> 16u) & 255u), float((h >> 8u) & 255u), float(h & 255u)) / 255.0;
}
