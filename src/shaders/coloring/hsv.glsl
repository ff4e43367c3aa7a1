// HSV (hue wraps, all in [0, 1]) to RGB, branch free. Call: vec3 rgb = hsv2rgb(vec3(h, s, v));
vec3 hsv2rgb(vec3 c) {
  vec3 p = abs(fract(c.x + vec3(1.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0);
  return c.z * mix(vec3(1.0), clamp(p - 1.0, 0.0, 1.0), c.y);
}
