// The palette fitted to the view (see colorings/fit.ts, whose FIT_BINS is the 16 here): the mean of the
// share of the view's escaped pixels below a level and the level's place in the view's range.
uniform int c_fit;
uniform float c_fitLevels[17];

float fitLevel(float nu) {
  return log((nu >= 0.0 ? min(nu, 1.0e30) : 0.0) + 1.0);
}

float fitted(float level) {
  float lo = c_fitLevels[0];
  float hi = c_fitLevels[16];
  if (!(level > lo)) return 0.0;
  if (!(level < hi)) return 1.0;
  float share = 1.0;
  for (int k = 0; k < 16; k++) {
    float a = c_fitLevels[k];
    float b = c_fitLevels[k + 1];
    if (level < b) {
      share = (float(k) + (b > a ? (level - a) / (b - a) : 0.0)) / 16.0;
      break;
    }
  }
  return 0.5 * share + 0.5 * (level - lo) / (hi - lo);
}
