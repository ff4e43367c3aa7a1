// Smooth: the continuous iteration count through a cyclic palette; bounded points take the interior color.
uniform float c_density;
uniform float c_offset;
uniform vec3 c_interior;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.count >= 0.0)) return c_interior;
  // NaN fails the comparison and infinity is capped, so bad channels never reach log() or fract().
  float level = fitLevel(ch.nu);
  if (c_fit == 1) return palette(c_offset + c_density * fitted(level));
  return palette(c_offset + c_density * 0.25 * level);
}
