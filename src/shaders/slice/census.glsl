// The census of a frame's saved escape state (`slice/state` layout), per 16×16 block of the frame: pixels
// still running at the limit s_limit (an escape after it counts as running) and pixels proven bounded
// (FINISHED), so the renderer reads back 1/256 of the frame to learn how the limit did.
precision highp sampler2D;
uniform sampler2D s_state0;
uniform ivec2 s_size;
uniform float s_limit;

void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * 16;
  float running = 0.0;
  float proven = 0.0;
  for (int y = 0; y < 16; y++) {
    for (int x = 0; x < 16; x++) {
      ivec2 p = origin + ivec2(x, y);
      if (p.x >= s_size.x || p.y >= s_size.y) continue;
      vec4 a = texelFetch(s_state0, p, 0);
      if (a.w == 1.0) proven += 1.0;
      else if (a.w == 0.0 || a.z > s_limit) running += 1.0;
    }
  }
  fragColor = vec4(running, proven, 0.0, 1.0);
}
