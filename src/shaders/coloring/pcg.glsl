// PCG hash on uint (Jarzynski & Olano 2020): unsigned arithmetic wraps mod 2^32 on every GPU, so the CPU
// CPU reference (colorings/hash.ts) matches bit for bit, unlike fract(sin(x) * 43758.5). Call: uint h = pcg(v);
uint pcg(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Hash of pixel (i, j) under a seed.
uint pixelHash(uvec2 p, uint seed) {
  return pcg(p.x + pcg(p.y + pcg(seed)));
}
