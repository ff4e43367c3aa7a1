import { describe, expect, it } from 'vitest';
import {
  df64Add,
  df64Mul,
  df64Offset,
  df64Pixel,
  df64Sqr,
  split,
  splitDouble,
  twoProd,
  twoSqr,
  twoSum,
  type Df64,
  type Df64Params,
} from '../../../src/precision/df64/arithmetic.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { casePlane, referenceCase, type ReferenceCase } from '../../support/referenceCases.ts';

const f = Math.fround;

/** Deterministic float32 values with exponents in ±`spread` (a 32-bit LCG). */
function floats(count: number, spread: number, seed = 1): number[] {
  let state = seed;
  const next = (): number => {
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    return state / 2 ** 32;
  };
  const out: number[] = [];
  for (let k = 0; k < count; k++) {
    const sign = next() < 0.5 ? -1 : 1;
    out.push(f(sign * (1 + next()) * 2 ** Math.round((next() * 2 - 1) * spread)));
  }
  return out;
}

const ulp = (x: number): number => 2 ** (Math.floor(Math.log2(Math.abs(x))) - 23);
const value = (a: Df64): number => a[0] + a[1];

describe('df64 error-free transforms (CPU mirror)', () => {
  it('twoSum is exact: s + e = a + b, |e| ≤ ulp(s)/2, both float32', () => {
    const a = floats(2000, 12, 3);
    const b = floats(2000, 12, 7);
    for (let k = 0; k < a.length; k++) {
      const [s, e] = twoSum(a[k]!, b[k]!);
      // exponents differ by < 29, so a + b is exact in double
      expect(s + e).toBe(a[k]! + b[k]!);
      expect(f(s)).toBe(s);
      expect(f(e)).toBe(e);
      if (s !== 0) expect(Math.abs(e)).toBeLessThanOrEqual(ulp(s) / 2);
    }
    expect(twoSum(1, f(1e-9))).toEqual([1, f(1e-9)]);
  });

  it('split gives halves of at most 12 significant bits that sum to the input', () => {
    for (const a of floats(2000, 30, 11)) {
      const [hi, lo] = split(a);
      expect(hi + lo).toBe(a);
      for (const half of [hi, lo]) {
        if (half === 0) continue;
        const mantissa = Math.abs(half) / 2 ** (Math.floor(Math.log2(Math.abs(half))) - 11);
        expect(Number.isInteger(mantissa)).toBe(true);
      }
    }
  });

  it('twoProd and twoSqr are exact: p + e = a·b (48 bits fit a double)', () => {
    const a = floats(2000, 30, 5);
    const b = floats(2000, 30, 9);
    for (let k = 0; k < a.length; k++) {
      const [p, e] = twoProd(a[k]!, b[k]!);
      expect(p + e).toBe(a[k]! * b[k]!);
      expect(f(e)).toBe(e);
      const [q, d] = twoSqr(a[k]!);
      expect(q + d).toBe(a[k]! * a[k]!);
    }
  });

  it('df64 add, mul and sqr keep about 46 bits, cancellation included', () => {
    const xs = floats(1000, 4, 13).map((x, k) => splitDouble(x * (1 + k * 1.2345678901e-9)));
    const ys = floats(1000, 4, 17).map((x, k) => splitDouble(x * (1 - k * 3.21e-10)));
    let worst = 0;
    for (let k = 0; k < xs.length; k++) {
      const x = xs[k]!;
      const y = ys[k]!;
      const cases: [Df64, number][] = [
        [df64Add(x, y), value(x) + value(y)],
        [df64Mul(x, y), value(x) * value(y)],
        [df64Sqr(x), value(x) * value(x)],
        // a − (a + tiny): the result keeps the low parts that float32 alone would drop
        [df64Add(x, [-x[0], -x[1] + f(value(x) * 1e-12)]), f(value(x) * 1e-12)],
      ];
      for (const [got, want] of cases) {
        const scaleOf = Math.max(Math.abs(value(x)), Math.abs(value(y))) ** 2;
        worst = Math.max(worst, Math.abs(value(got) - want) / scaleOf);
      }
    }
    expect(worst).toBeLessThan(2 ** -45);
  });
});

function paramsOf(c: ReferenceCase): Df64Params {
  return {
    plane: casePlane(c),
    power: 2,
    maxiter: c.maxiter,
    bailout: c.bailout,
    ...(c.c ? { c: [Number(c.c[0]), Number(c.c[1])] as const } : {}),
    interiorCheck: true,
    periodicity: true,
  };
}

/** Share of stable samples where the CPU df64 mirror gives the reference count. */
function exactShare(id: string): { stable: number; exact: number } {
  const c = referenceCase(id);
  const params = paramsOf(c);
  const { stable, exact } = compareCounts(
    c.samples,
    (s) =>
      df64Pixel(params, c.center, df64Offset(s.i, s.j, c.width, c.height, c.scale, c.rotation ?? 0)).count,
  );
  if (stable === 0) throw new Error(`${id}: no stable samples`);
  return { stable, exact };
}

describe('df64 mirror against the MPFR reference', () => {
  it.each(['pub-full', 'pub-julia'])('%s: every stable sample exact', (id) => {
    expect(exactShare(id).exact).toBe(1);
  });

  it('pub-seahorse-1e-5 (float32 breaks here): ≥ 99 % of stable samples exact', () => {
    const { stable, exact } = exactShare('pub-seahorse-1e-5');
    console.log(
      `df64 mirror, pub-seahorse-1e-5: ${(exact * 100).toFixed(1)} % of ${stable} stable samples exact`,
    );
    expect(exact).toBeGreaterThanOrEqual(0.99);
  });

  it('c = −0.75 + 10^−k·i needs 3, 33, 315, 3143 iterations (OEIS A097486)', () => {
    const params: Df64Params = { plane: 'parameter', power: 2, maxiter: 100000, bailout: 2 };
    const counts = [0, 1, 2, 3].map((k) => df64Pixel(params, ['-0.75', `${10 ** -k}`], [0, 0]).count);
    expect(counts).toEqual([3, 33, 315, 3143]);
  });
});

describe('df64 at the extremes: finite channels, no NaN', () => {
  const finite = (ch: { count: number; nu: number; trap: number }): void => {
    expect(Number.isFinite(ch.count) && Number.isFinite(ch.nu) && Number.isFinite(ch.trap)).toBe(true);
  };

  it('|c| = 1e6, bailout 1e10, maxiter 1, and a power-32 overflow past float32', () => {
    const base = { plane: 'parameter', power: 2, maxiter: 1000, bailout: 2, trap: true } as const;
    const far = df64Pixel(base, ['1e6', '-1e6'], [0, 0]);
    expect(far.count).toBe(1);
    finite(far);
    const wide = df64Pixel({ ...base, bailout: 1e10 }, ['1e6', '1e6'], [0, 0]);
    expect(wide.count).toBe(2);
    finite(wide);
    const once = df64Pixel({ ...base, maxiter: 1 }, ['-0.5', '0'], [0, 0]);
    expect(once).toMatchObject({ count: -1, cls: 1 });
    finite(once);
    // z₂ = c^32 with |c| = 1e6 overflows float32 to inf (and its low part to NaN): it still escapes at 2
    const overflow = df64Pixel({ ...base, power: 32, bailout: 1e10 }, ['1e6', '0'], [0, 0]);
    expect(overflow.count).toBe(2);
    finite(overflow);
    const julia = df64Pixel(
      { plane: 'dynamical', power: 3, maxiter: 50, bailout: 1e10, c: [1e6, 1e6], trap: true },
      ['0', '0'],
      [0, 0],
    );
    expect(julia.count).toBe(2);
    finite(julia);
  });
});
