import { describe, expect, it } from 'vitest';
import { keyframeSchema } from '../../src/document/schema.ts';
import { jitteredScene, sampleJitter } from '../../src/renderers/webgl2/accumulate.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';

describe('ray-march anti-aliasing samples', () => {
  it('start at the pixel centre and spread evenly inside the pixel', () => {
    expect(sampleJitter(0)).toEqual([0, 0]);
    const n = 64;
    const cells = new Set<string>();
    for (let k = 1; k <= n; k++) {
      const [x, y] = sampleJitter(k);
      expect(Math.abs(x)).toBeLessThan(0.5);
      expect(Math.abs(y)).toBeLessThan(0.5);
      cells.add(`${Math.floor((x + 0.5) * 4)},${Math.floor((y + 0.5) * 4)}`);
    }
    // A low-discrepancy sequence fills every cell of a 4×4 grid within 64 samples.
    expect(cells.size).toBe(16);
  });

  it('replace only the sample offset, so every sample reuses the same program', () => {
    const spec = keyframeScene(keyframeSchema.parse({ fractal: { type: 'mandelbulb' } }), {
      width: 32,
      height: 24,
    });
    const moved = jitteredScene(spec, [0.25, -0.125]);
    const uniforms = (s: typeof spec) => Object.assign({}, ...s.program!.color.map((p) => p.uniforms));
    expect(uniforms(spec).r_jitter).toEqual([0, 0]);
    expect(uniforms(moved).r_jitter).toEqual([0.25, -0.125]);
    expect(moved.program!.color.map((p) => p.chunks)).toEqual(spec.program!.color.map((p) => p.chunks));
    expect(moved.program!.raw).toBe(spec.program!.raw);
  });
});
