// Complex plot at any depth: the pixel's offset from the view center (the reference point) as an
// extended-exponent number, so the pixel size may be 1e-1000. The fractal iterates deltas from it, one pass
// of iterations per draw.
uniform float r_pixelMant;  // pixel size = r_pixelMant · 2^r_pixelExp
uniform int r_pixelExp;
uniform vec2 r_rotation;    // (cos r, sin r)

void main() {
  vec2 pixel = pixelIndex();
  vec2 uv = vec2(pixel.x + 0.5 - 0.5 * u_imageSize.x, 0.5 * u_imageSize.y - pixel.y - 0.5) * r_pixelMant;
  FE dc = fe_norm(vec2(uv.x * r_rotation.x - uv.y * r_rotation.y, uv.x * r_rotation.y + uv.y * r_rotation.x), r_pixelExp);
  vec4 state0;
  vec4 state1;
  fractalPass(dc, state0, state1);
#slot output
}
