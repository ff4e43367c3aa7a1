import { describe, expect, it } from 'vitest';
import { buildBla, trailingZeros } from '../../../src/precision/bla/linearBla.ts';
import { BLA_MIN_LEVEL } from '../../../src/precision/pipeline/limits.ts';
import { maxOffsetLog2, pixelOffset } from '../../../src/precision/pipeline/view.ts';
import { perturbPixel } from '../../../src/precision/kernels/pixelMirror.ts';
import { caseOrbit, SEAHORSE } from '../../support/referenceCases.ts';

/** Seahorse 1e-30 at 64×36, 20,000 iterations: its orbit and BLA table, built once (the tests only read them). */
function build() {
  const {
    view,
    geometry: g,
    orbit,
  } = caseOrbit({
    fractal: 'mandelbrot',
    center: SEAHORSE,
    scale: '1e-30',
    width: 64,
    height: 36,
    maxiter: 20000,
    bailout: 2,
  });
  const bla = buildBla(orbit.main, true, maxOffsetLog2(view.width, view.height, g), 2);
  return { view, g, orbit, bla };
}
let shared: ReturnType<typeof build> | undefined;
const setup = () => (shared ??= build());

describe('bilinear approximation', () => {
  it('level k holds the steps of 2^k iterations from 1 + j·2^k, inside the orbit', () => {
    const { orbit, bla } = setup();
    expect(bla.levels).toBeGreaterThan(5);
    for (let k = 0; k < bla.levels; k++) {
      const len = 2 ** (BLA_MIN_LEVEL + k);
      // the last entry ends at or before the orbit's last point
      expect(1 + (bla.count[k]! - 1) * len + len).toBeLessThanOrEqual(orbit.main.length - 1);
      if (k > 0) expect(bla.offset[k]).toBe(bla.offset[k - 1]! + bla.count[k - 1]!);
    }
  });

  it('the validity radius never grows with the step length, and is smaller for double deltas', () => {
    const { bla } = setup();
    for (let k = 1; k < bla.levels; k++) {
      for (let j = 0; j < bla.count[k]!; j++) {
        const parent = bla.offset[k]! + j;
        // the entry of level k − 1 starting at the same index
        const child = bla.offset[k - 1]! + 2 * j;
        expect(bla.logR32[parent]!).toBeLessThanOrEqual(bla.logR32[child]!);
        expect(bla.logR64[parent]!).toBeLessThanOrEqual(bla.logR32[parent]!);
      }
    }
  });

  it('skips most iterations at depth and gives the counts of step-by-step iteration', () => {
    const { view, g, orbit, bla } = setup();
    const params = { plane: 'parameter', power: 2, maxiter: 20000, bailout: 2 } as const;
    let steps = 0;
    let iterations = 0;
    for (const [i, j] of [
      [0, 0],
      [63, 35],
      [32, 18],
      [10, 30],
    ] as const) {
      const dc = pixelOffset(view, g, i, j);
      const plain = perturbPixel(orbit, params, dc, 'f64');
      const fast = perturbPixel(orbit, params, dc, 'f32', { bla: { main: bla, rebase: bla } });
      expect(fast.count).toBe(plain.count);
      steps += fast.steps;
      iterations += plain.steps;
    }
    expect(steps / iterations).toBeLessThan(0.2);
  });

  it('trailing zeros', () => {
    expect([1, 2, 4, 12, 1024].map(trailingZeros)).toEqual([0, 1, 2, 2, 10]);
    expect(trailingZeros(0)).toBe(32);
  });
});
