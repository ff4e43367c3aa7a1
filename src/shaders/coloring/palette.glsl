// A cyclic gradient through up to 8 colors (sRGB), t wraps around.
uniform vec3 c_palette[8];
uniform int c_paletteSize;

vec3 palette(float t) {
  float x = fract(t) * float(c_paletteSize);
  int i = min(int(floor(x)), c_paletteSize - 1); // fract(t) * size can round up to size
  int j = i + 1 == c_paletteSize ? 0 : i + 1;
  return mix(c_palette[i], c_palette[j], x - floor(x));
}
