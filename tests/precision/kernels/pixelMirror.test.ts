import { describe, expect, it } from 'vitest';
import {
  caseOrbit,
  referenceCases,
  seahorseTarget,
  type ReferenceCase as Case,
} from '../../support/referenceCases.ts';
import { viewBla } from '../../../src/precision/bla/linearBla.ts';
import { BLA_MIN_LEVEL } from '../../../src/precision/pipeline/limits.ts';
import { decimalToFloatExp } from '../../../src/precision/numbers/bigFixed.ts';
import { pixelGeometry, pixelOffset, type DeepView } from '../../../src/precision/pipeline/view.ts';
import {
  offsetOf,
  perturbPixel,
  type DeltaPrecision,
  type PerturbParams,
} from '../../../src/precision/kernels/pixelMirror.ts';
import { referenceOrbit } from '../../../src/precision/orbit/referenceOrbit.ts';

const cases = referenceCases();

function renderSamples(c: Case, precision: DeltaPrecision) {
  const { view, geometry: g, orbit, params } = caseOrbit(c);
  let stable = 0;
  let exact = 0;
  let within1 = 0;
  let flips = 0;
  for (const s of c.samples) {
    const r = perturbPixel(orbit, params, pixelOffset(view, g, s.i, s.j), precision);
    if (!s.stable) continue;
    stable++;
    if (r.count === s.count) exact++;
    if (r.count < 0 !== s.count < 0) flips++;
    else if (Math.abs(r.count - s.count) <= 1) within1++;
  }
  return { stable, exact, within1, flips };
}

describe('perturbation against the MPFR reference counts', () => {
  for (const c of cases) {
    it(`${c.id}: double deltas match every stable sample`, () => {
      const r = renderSamples(c, 'f64');
      expect(r.exact).toBe(r.stable);
    });
    it(`${c.id}: float32 deltas (the GPU algorithm) ≥ 95 % exact, ≥ 99 % within one, no in/out flips`, () => {
      const r = renderSamples(c, 'f32');
      expect(r.flips).toBe(0);
      expect(r.exact / r.stable).toBeGreaterThanOrEqual(0.95);
      expect(r.within1 / r.stable).toBeGreaterThanOrEqual(0.99);
    });
  }
});

const mandel = (maxiter: number, bailout = 2): PerturbParams => ({
  plane: 'parameter',
  power: 2,
  maxiter,
  bailout,
});

function deltaOf(re: string, im: string) {
  const a = decimalToFloatExp(re);
  const b = decimalToFloatExp(im);
  const e = Math.max(a.mant === 0 ? -Infinity : a.exp, b.mant === 0 ? -Infinity : b.exp);
  return offsetOf(a.mant * 2 ** (a.exp - e), b.mant * 2 ** (b.exp - e), e);
}

describe('known exact counts', () => {
  // OEIS A097486: c = −0.75 + 10^−k i escapes (radius 2) after these many iterations
  const A097486 = [3, 33, 315, 3143, 31417, 314160];
  const orbit = referenceOrbit({
    plane: 'parameter',
    power: 2,
    center: ['-0.75', '0'],
    maxiter: 400000,
    bailout: 2,
    bits: 128,
  });
  A097486.forEach((count, k) => {
    it(`−0.75 + 1e-${k} i escapes at ${count} (perturbed from −0.75, double deltas)`, () => {
      expect(perturbPixel(orbit, mandel(400000), deltaOf('0', `1e-${k}`), 'f64').count).toBe(count);
    });
  });
  it('float32 deltas keep the A097486 counts through k = 4', () => {
    for (let k = 0; k <= 4; k++) {
      expect(perturbPixel(orbit, mandel(400000), deltaOf('0', `1e-${k}`), 'f32').count).toBe(A097486[k]);
    }
  });
  it('a parabolic crawl of 314160 float32 steps is flagged unreliable; double deltas are exact and trusted', () => {
    // float32 deltas miss the count by 2 here: the backward error must say so rather than return it silently
    const dc = deltaOf('0', '1e-5');
    const f32 = perturbPixel(orbit, mandel(400000), dc, 'f32');
    expect(f32.unreliable).toBe(true);
    const f64 = perturbPixel(orbit, mandel(400000), dc, 'f64');
    expect(f64.count).toBe(314160);
    expect(f64.unreliable).toBe(false);
    expect(f64.backward).toBeLessThan(1e-6);
  });

  it('Misiurewicz c = i: n(i + δ/ρ⁸ʲ) = n(i + δ) + 16j down to 1e-1020', () => {
    // ρ = 4(1 + i) is the multiplier of the 2-cycle {−1 + i, −i}; ρ⁸ = 2^20 exactly
    const ref = referenceOrbit({
      plane: 'parameter',
      power: 2,
      center: ['0', '1'],
      maxiter: 5000,
      bailout: 2,
      bits: 64,
    });
    const d = offsetOf(0.37, 0.21, -12);
    const base = perturbPixel(ref, mandel(5000), d, 'f64').count;
    expect(base).toBeGreaterThan(0);
    for (const precision of ['f64', 'f32'] as const) {
      for (let j = 1; j <= 170; j += 13) {
        const n = perturbPixel(ref, mandel(5000), { ...d, e: d.e - 20 * j }, precision).count;
        expect(n, `${precision} j=${j}`).toBe(base + 16 * j);
      }
    }
  });
});

describe('stiff and extreme views', () => {
  function image(view: DeepView, params: PerturbParams, precision: DeltaPrecision = 'f32') {
    const g = pixelGeometry(view);
    const orbit = referenceOrbit({
      plane: params.plane,
      power: params.power,
      center: view.center,
      maxiter: params.maxiter,
      bailout: params.bailout,
      bits: g.bits,
    });
    const out: number[] = [];
    for (let j = 0; j < view.height; j++) {
      for (let i = 0; i < view.width; i++) {
        const r = perturbPixel(orbit, params, pixelOffset(view, g, i, j), precision);
        expect(Number.isNaN(r.count) || Number.isNaN(r.nu)).toBe(false);
        out.push(r.count);
      }
    }
    return out;
  }
  const nearI = (scale: string): DeepView => ({
    center: ['0', '1'],
    scale,
    rotation: 0.3,
    width: 12,
    height: 8,
  });

  for (const scale of ['1e-300', '1e-1000']) {
    it(`scale ${scale} near c = i renders without NaN, and is not blank`, () => {
      const counts = image(nearI(scale), mandel(6000));
      expect(new Set(counts).size).toBeGreaterThan(1);
      expect(counts.every((n) => n > 0)).toBe(true);
    });
  }
  it('maxiter 1: only points with |c| > 2 escape', () => {
    const counts = image({ center: ['0', '0'], scale: '6', rotation: 0, width: 9, height: 9 }, mandel(1));
    expect(counts).toContain(1);
    expect(counts).toContain(-1);
  });
  it('bailout 1e10 gives the same in/out picture, later counts', () => {
    const view: DeepView = {
      center: ['-0.7436438870371587', '0.1318259042053120'],
      scale: '1e-5',
      rotation: 0,
      width: 8,
      height: 6,
    };
    const a = image(view, mandel(3000, 2));
    const b = image(view, mandel(3000, 1e10));
    for (let k = 0; k < a.length; k++) {
      expect(b[k]! < 0).toBe(a[k]! < 0);
      if (a[k]! > 0) expect(b[k]!).toBeGreaterThanOrEqual(a[k]!);
    }
  });
  it('a center far outside the set (|c| = 1e6) escapes at once', () => {
    expect(
      image({ center: ['1e6', '0'], scale: '1e-20', rotation: 0, width: 3, height: 2 }, mandel(100)),
    ).toEqual([1, 1, 1, 1, 1, 1]);
  });
  it('a 1-pixel image is the center point', () => {
    expect(
      image({ center: ['-0.75', '0.1'], scale: '1e-30', rotation: 0, width: 1, height: 1 }, mandel(1000)),
    ).toEqual([33]);
  });
  it('a Julia set zoomed to 1e-40 matches double deltas', () => {
    const view: DeepView = { center: ['0.1', '0.6'], scale: '1e-40', rotation: 0, width: 6, height: 4 };
    const params: PerturbParams = { plane: 'dynamical', power: 2, maxiter: 2000, bailout: 2 };
    const g = pixelGeometry(view);
    const orbit = referenceOrbit({
      plane: 'dynamical',
      power: 2,
      center: view.center,
      c: [-0.8, 0.156],
      maxiter: 2000,
      bailout: 2,
      bits: g.bits,
    });
    for (let i = 0; i < 6; i++) {
      const dc = pixelOffset(view, g, i, 1);
      const a = perturbPixel(orbit, params, dc, 'f32');
      const b = perturbPixel(orbit, params, dc, 'f64');
      expect(a.count).toBe(b.count);
      expect(b.count).not.toBe(0);
    }
  });
  it('multibrot power 3 perturbation agrees with direct double iteration', () => {
    const view: DeepView = { center: ['-0.2', '0.7'], scale: '0.4', rotation: 0, width: 8, height: 6 };
    const params: PerturbParams = { plane: 'parameter', power: 3, maxiter: 200, bailout: 2 };
    const g = pixelGeometry(view);
    const orbit = referenceOrbit({
      plane: 'parameter',
      power: 3,
      center: view.center,
      maxiter: 200,
      bailout: 2,
      bits: g.bits,
    });
    for (let j = 0; j < 6; j++) {
      for (let i = 0; i < 8; i++) {
        const u = ((i + 0.5 - 4) * 0.4) / 6;
        const v = ((3 - j - 0.5) * 0.4) / 6;
        let x = 0;
        let y = 0;
        let n = -1;
        for (let k = 1; k <= 200; k++) {
          [x, y] = [x * x * x - 3 * x * y * y - 0.2 + u, 3 * x * x * y - y * y * y + 0.7 + v];
          if (x * x + y * y > 4) {
            n = k;
            break;
          }
        }
        expect(perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64').count).toBe(n);
      }
    }
  });
});

describe("the loop's tallies", () => {
  it('steps split into single iterations and BLA skips of at least 2^BLA_MIN_LEVEL; rebases and departures counted', () => {
    const c = seahorseTarget(16, 9);
    const { view, geometry: g, orbit, params } = caseOrbit(c);
    const logMaxDc = Math.log2(Math.hypot(c.width / 2, c.height / 2) * g.mant) + g.exp;
    const bla = viewBla(orbit, true, 2, logMaxDc).tables;
    const pixel = { mant: g.mant, exp: g.exp };
    let skips = 0;
    let rebases = 0;
    let departed = 0;
    for (let j = 0; j < c.height; j++)
      for (let i = 0; i < c.width; i++) {
        const dc = pixelOffset(view, g, i, j);
        const plain = perturbPixel(orbit, params, dc, 'f32', { pixel });
        expect(plain.skips).toBe(0);
        expect(plain.steps).toBe(plain.count < 0 ? c.maxiter : plain.count);
        const r = perturbPixel(orbit, params, dc, 'f32', { pixel, bla });
        const iterations = r.count < 0 ? c.maxiter : r.count;
        // the iterations the skips covered, each skip at least 2^BLA_MIN_LEVEL of them
        expect(iterations - (r.steps - r.skips)).toBeGreaterThanOrEqual(2 ** BLA_MIN_LEVEL * r.skips);
        expect(r.departed).toBeLessThanOrEqual(r.steps - r.skips);
        skips += r.skips;
        rebases += r.rebases;
        departed += r.departed;
      }
    // the seahorse's pixels leave the reference orbit (a rebase each, at least) after a prefix of skips
    expect(skips).toBeGreaterThan(c.width * c.height);
    expect(rebases).toBeGreaterThanOrEqual(c.width * c.height);
    expect(departed).toBeGreaterThan(0);
  });
});
