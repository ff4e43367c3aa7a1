import { decimalToFloatExp } from '../src/precision/numbers/bigFixed.ts';
import {
  offsetOf,
  perturbPixel,
  type PixelOffset,
  type PixelResult,
} from '../src/precision/kernels/pixelMirror.ts';
import { referenceOrbit, type ReferenceOrbit } from '../src/precision/orbit/referenceOrbit.ts';
import { pointReference } from '../tests/support/referenceCases.ts';

/**
 * "Exact counts of our own" (CPU, Node): OEIS A097486 at c = −0.75 + 10^−k i, the cusp c = 1/4 + 1e-12, and
 * the Misiurewicz self-similarity at c = i, one point each, perturbed from a nearby exact reference orbit
 * with float32 deltas (the GPU algorithm, mirrored) and double deltas.
 */
export function exactChecks(): string[] {
  const lines: string[] = [];
  const mandel = (maxiter: number) => ({ plane: 'parameter' as const, power: 2, maxiter, bailout: 2 });
  const im = (text: string): PixelOffset => {
    const d = decimalToFloatExp(text);
    return offsetOf(0, d.mant, d.exp);
  };
  const re = (text: string): PixelOffset => {
    const d = decimalToFloatExp(text);
    return offsetOf(d.mant, 0, d.exp);
  };
  const doubleCount = pointReference({ fractal: 'mandelbrot', maxiter: 3_200_000, bailout: 2 });
  // exact reference orbits of Mandelbrot (bailout 2) at decimal centers
  const orbitAt = (center: readonly [string, string], maxiter: number, bits: number) =>
    referenceOrbit({ plane: 'parameter', power: 2, center, maxiter, bailout: 2, bits });
  // a count the backward error flags is one the renderer would recompute: say so next to it
  const shown = (r: PixelResult): string => `${r.count}${r.unreliable ? ' (flagged)' : ''}`;
  lines.push(
    '| check | exact | double direct | perturbation f32 deltas | perturbation f64 deltas | time (f32 / f64) |',
  );
  lines.push('| --- | ---: | ---: | ---: | ---: | ---: |');
  const A097486 = [3, 33, 315, 3143, 31417, 314160, 3141593];
  const ref = orbitAt(['-0.75', '0'], 3_200_000, 96);
  // one table row: the exact count, the direct double one, and `at` perturbed from `orbit` with float32 and
  // with double deltas, each timed
  const row = (check: string, exact: number, direct: number, orbit: ReferenceOrbit, at: PixelOffset) => {
    const a = performance.now();
    const p32 = shown(perturbPixel(orbit, mandel(3_200_000), at, 'f32'));
    const b = performance.now();
    const p64 = shown(perturbPixel(orbit, mandel(3_200_000), at, 'f64'));
    const e = performance.now();
    lines.push(
      `| ${check} | ${exact} | ${direct} | ${p32} | ${p64} | ${(b - a).toFixed(0)} / ${(e - b).toFixed(0)} ms |`,
    );
  };
  A097486.forEach((exact, k) =>
    row(`A097486 −0.75 + 1e-${k} i`, exact, doubleCount(-0.75, 10 ** -k), ref, im(`1e-${k}`)),
  );
  const cusp = orbitAt(['0.25', '0'], 3_200_000, 96);
  row('c = 1/4 + 1e-12', 3141591, doubleCount(0.25 + 1e-12, 0), cusp, re('1e-12'));
  lines.push('');
  lines.push(
    `Reference orbits (BigInt, 96 bits, 3.2e6 iterations): −0.75 in ${ref.ms.toFixed(0)} ms, 1/4 in ${cusp.ms.toFixed(0)} ms.`,
  );
  // Misiurewicz c = i: ρ = 4(1 + i), ρ⁸ = 2^20, so n(i + δ·2^-20j) = n(i + δ) + 16j at every depth
  const mis = orbitAt(['0', '1'], 10000, 64);
  const d = offsetOf(0.37, 0.21, -12);
  const base = perturbPixel(mis, mandel(10000), d, 'f64').count;
  let ok32 = 0;
  let ok64 = 0;
  let total = 0;
  for (let j = 1; j <= 500; j++) {
    total++;
    const dj = { ...d, e: d.e - 20 * j };
    if (perturbPixel(mis, mandel(10000), dj, 'f32').count === base + 16 * j) ok32++;
    if (perturbPixel(mis, mandel(10000), dj, 'f64').count === base + 16 * j) ok64++;
  }
  lines.push(
    `Misiurewicz c = i, n(i + δ·2^−20j) = n(i + δ) + 16j for j = 1…500 (depth down to 1e−${Math.round(500 * 20 * Math.log10(2) + 12 * Math.log10(2))}): ` +
      `float32 deltas ${ok32}/${total}, double deltas ${ok64}/${total}.`,
  );
  return lines;
}
