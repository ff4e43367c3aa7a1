// Program prologue: precision, the output, the image/tile geometry and the channel record every
// complex-plot fractal fills (count, class, continuous count, orbit trap).
precision highp float;
precision highp int;

layout(location = 0) out vec4 fragColor;  // a location, so a program may add more outputs (deep passes)

uniform vec2 u_imageSize;   // full image W, H in pixels
uniform vec2 u_tileOrigin;  // this tile's lower-left pixel in the full image (GL orientation)

struct Channels {
  float count;  // iterations to escape / converge, -1 when it did not
  float cls;    // 0 escaped, 1 bounded; root index for root finders, -1 none
  float nu;     // continuous iteration count
  float trap;   // orbit-trap distance
};

// Pixel (i, j) of the pixel contract: i from the left, j from the top.
vec2 pixelIndex() {
  vec2 p = gl_FragCoord.xy - 0.5 + u_tileOrigin;
  return vec2(p.x, u_imageSize.y - 1.0 - p.y);
}
