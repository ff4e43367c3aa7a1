// Root coloring for Newton basins: a hue per root (class), spaced by the golden angle so any number of roots
// stay apart, darkened by the convergence count; class < 0 ("no root", an attracting cycle) takes its own
// color. Any escape fractal works: class 0 escaped, 1 bounded.
#include <coloring/hsv>
uniform float c_hueOffset;
uniform float c_saturation;
uniform float c_shading; // brightness falls as exp(-shading * count)
uniform int c_smooth;    // 1: use the continuous count nu when the fractal provides one
uniform vec3 c_noRoot;

vec3 coloring(Channels ch, vec2 pixel) {
  if (!(ch.cls >= 0.0)) return c_noRoot;
  float s = (c_smooth == 1 && ch.nu >= 0.0) ? ch.nu : (ch.count >= 0.0 ? ch.count : 0.0);
  float v = exp(-c_shading * min(s, 1.0e4));
  return hsv2rgb(vec3(fract(c_hueOffset + floor(ch.cls + 0.5) * 0.3819660113), c_saturation, v));
}
