// The palette fitted to the view: the share of the view's escaped pixels below a level (see colorings/fit.ts,
// whose FIT_BINS is the 16 here).
uniform int c_fit;
uniform float c_fitLevels[17];

float fitLevel(float nu) {
  return log((nu >= 0.0 ? min(nu, 1.0e30) : 0.0) + 1.0);
}

float fitted(float level) {
  if (!(level > c_fitLevels[0])) return 0.0;
  for (int k = 0; k < 16; k++) {
    float a = c_fitLevels[k];
    float b = c_fitLevels[k + 1];
    if (level < b) return (float(k) + (b > a ? (level - a) / (b - a) : 0.0)) / 16.0;
  }
  return 1.0;
}
