/**
 * PCG hash (Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 2020) on 32-bit unsigned integers.
 * The paper's `fract(sin(dot) * 43758.5453)` depends on each GPU's sin precision; integer arithmetic wraps
 * identically everywhere, so this CPU reference of `coloring/pcg.glsl` agrees with the GPU bit for bit.
 */
export function pcg(v: number): number {
  const state = (Math.imul(v >>> 0, 747796405) + 2891336453) >>> 0;
  const word = Math.imul(((state >>> ((state >>> 28) + 4)) ^ state) >>> 0, 277803737) >>> 0;
  return ((word >>> 22) ^ word) >>> 0;
}

/** Hash of a pixel (i, j) under a seed: nested PCG, as `pcg3` in the chunk. */
export function pixelHash(i: number, j: number, seed: number): number {
  return pcg((i + pcg((j + pcg(seed)) >>> 0)) >>> 0);
}
