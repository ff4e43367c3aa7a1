import { describe, expect, it } from 'vitest';
import { caseOrbit, referenceCase, seahorseTarget, type CaseView } from '../../support/referenceCases.ts';
import { maxOffsetLog2 } from '../../../src/precision/pipeline/view.ts';
import { BLA_MIN_LEVEL } from '../../../src/precision/pipeline/limits.ts';
import { rowsOrbits, type PlainOrbit } from '../../../src/precision/bla/plain.ts';
import {
  buildQuadBla,
  buildQuadBlaSliced,
  QUAD_MIN_LOG_DC,
  type QuadBla,
} from '../../../src/precision/bla/quadBla.ts';

const TARGET = seahorseTarget(32, 18);

const JULIA: CaseView = { ...referenceCase('pub-julia'), width: 32, height: 18 };

/** A view's orbit and quadratic table, built once a view (the tests only read them). */
const tables = new Map<CaseView, { quad: QuadBla | null; orbit: PlainOrbit; s: number }>();
function table(c: CaseView): { quad: QuadBla; orbit: PlainOrbit; s: number } {
  let t = tables.get(c);
  if (!t) {
    const { geometry: g, orbit } = caseOrbit(c);
    const logMaxDc = maxOffsetLog2(c.width, c.height, g);
    const { main } = rowsOrbits(orbit);
    const quad = buildQuadBla(main, c.fractal === 'mandelbrot', logMaxDc, c.bailout);
    tables.set(c, (t = { quad, orbit: main, s: c.fractal === 'mandelbrot' ? 2 ** logMaxDc : 0 }));
  }
  expect(t.quad).not.toBeNull();
  return { ...t, quad: t.quad! };
}

type C = readonly [number, number];
const mul = (a: C, b: C): C => [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]];
const add = (...xs: C[]): C => [xs.reduce((t, x) => t + x[0], 0), xs.reduce((t, x) => t + x[1], 0)];
const abs = (a: C) => Math.hypot(a[0], a[1]);
const polar = (r: number, t: number): C => [r * Math.cos(t), r * Math.sin(t)];

/** Entry e of stored level k: its coefficients, radius, bound and first reference index. */
function entry(q: QuadBla, k: number, j: number) {
  const e = q.offset[k]! + j;
  const c = (x: Float64Array, y: Float64Array): C => [x[e]!, y[e]!];
  const t = Array.from(q.t.subarray(4 * e, 4 * e + 4));
  return {
    A: c(q.ax, q.ay),
    B: c(q.bx, q.by),
    C: c(q.cx, q.cy),
    E: c(q.ex, q.ey),
    F: c(q.fx, q.fy),
    R: Math.sqrt(q.r2[e]!),
    bound: (r: number) => t[0]! + r * (t[1]! + r * (t[2]! + r * t[3]!)),
    start: 1 + j * 2 ** (BLA_MIN_LEVEL + k),
    length: 2 ** (BLA_MIN_LEVEL + k),
  };
}

/** The l steps δ ← 2Zδ + δ² + b·δc themselves, in doubles (their roundings are ~2^-50, the bound's 2^-32). */
function iterate(orbit: PlainOrbit, start: number, length: number, d: C, dc: C, b: number): C[] {
  const path: C[] = [];
  for (let m = start; m < start + length; m++) {
    const Z2: C = [2 * orbit.x[m]!, 2 * orbit.y[m]!];
    d = add(mul(Z2, d), mul(d, d), [b * dc[0], b * dc[1]]);
    path.push(d);
  }
  return path;
}

describe('the quadratic BLA table', () => {
  for (const [name, c] of [
    ['seahorse 1e-12', TARGET],
    ['seahorse 1e-14', { ...referenceCase('pub-seahorse-1e-14'), width: 32, height: 18 }],
    ['Julia', JULIA],
  ] as const) {
    it(`${name}: every sampled skip lands within its bound of the steps it replaces`, () => {
      const { quad, orbit, s } = table(c);
      const b = c.fractal === 'mandelbrot' ? 1 : 0;
      let checked = 0;
      for (let k = 0; k < quad.levels; k++) {
        const n = quad.count[k]!;
        for (let j = 0; j < n; j += Math.max(1, Math.floor(n / 12))) {
          const x = entry(quad, k, j);
          if (!(x.R > 0)) continue;
          for (const [fr, fs, angle] of [
            [1, 1, 0.3],
            [1, 0, 2.1],
            [0.4, 1, 4.0],
            [0.05, 0.5, 5.5],
          ] as const) {
            const r = x.R * fr;
            const d = polar(r, angle + j);
            const dc = polar(s * fs, 1.7 * angle + k);
            const path = iterate(orbit, x.start, x.length, d, dc, b);
            const exact = path[path.length - 1]!;
            const model = add(
              mul(x.A, d),
              mul(x.B, dc),
              mul(x.C, mul(d, d)),
              mul(x.E, mul(d, dc)),
              mul(x.F, mul(dc, dc)),
            );
            const size =
              abs(mul(x.A, d)) + abs(mul(x.B, dc)) + abs(mul(x.C, mul(d, d))) + abs(mul(x.F, mul(dc, dc)));
            // the roundings of both sides, far below the truncation the bound allows
            const slack = 2 ** -44 * size;
            const err = abs(add(exact, [-model[0], -model[1]]));
            expect(err, `level ${k} entry ${j}`).toBeLessThanOrEqual(x.bound(r) + slack);
            // and the bound keeps its promise: the loose table's truncation, 2^-32 of the linear terms
            expect(x.bound(r)).toBeLessThanOrEqual(2 ** -32 * (abs(x.A) * r + abs(x.B) * s) * (1 + 1e-9));
            // no point inside the skip escapes: it never tests them
            for (let m = 0; m + 1 < path.length; m++) {
              const at = x.start + m + 1;
              expect(Math.hypot(orbit.x[at]! + path[m]![0], orbit.y[at]! + path[m]![1])).toBeLessThanOrEqual(
                c.bailout,
              );
            }
            checked++;
          }
        }
      }
      expect(checked).toBeGreaterThan(40);
      expect(quad.levels).toBeGreaterThanOrEqual(4);
    });
  }

  it('four-step skips reach |δ| = 2^-19·|Z| and beyond, where the loose linear radius stops at 2^-24·|Z|', () => {
    const { quad, orbit } = table(TARGET);
    let wide = 0;
    for (let j = 0; j < quad.count[0]!; j++) {
      const x = entry(quad, 0, j);
      const z = Math.hypot(orbit.x[x.start]!, orbit.y[x.start]!);
      if (x.R > 2 ** -19 * z) wide++;
    }
    expect(wide / quad.count[0]!).toBeGreaterThan(0.8);
  });

  it('Julia (no δc term): B, E and F vanish', () => {
    const { quad } = table(JULIA);
    for (const key of ['bx', 'by', 'ex', 'ey', 'fx', 'fy'] as const)
      expect(quad[key].every((v) => v === 0)).toBe(true);
  });

  describe('in slices (a long orbit on the main thread)', () => {
    // 50,000 steps: some 60 ms of merges here, several slices
    const long: CaseView = { ...TARGET, scale: '1e-30', maxiter: 50_000 };
    const { geometry: g, orbit } = caseOrbit(long);
    const logMaxDc = maxOffsetLog2(long.width, long.height, g);
    const { main } = rowsOrbits(orbit);

    it('gives the browser turns while it builds, and the same table as one piece', async () => {
      let turns = 0;
      const timer = setInterval(() => turns++, 0);
      const sliced = await buildQuadBlaSliced(main, true, logMaxDc, 2);
      clearInterval(timer);
      expect(turns).toBeGreaterThan(0);
      expect(sliced).toEqual(buildQuadBla(main, true, logMaxDc, 2));
    });

    it('stops with an AbortError once its render is cancelled', async () => {
      const controller = new AbortController();
      controller.abort();
      await expect(buildQuadBlaSliced(main, true, logMaxDc, 2, controller.signal)).rejects.toMatchObject({
        name: 'AbortError',
      });
    });
  });

  it('is not built for views too deep for its magnitudes, nor for an orbit too short for a level', () => {
    const { orbit } = table(TARGET);
    expect(buildQuadBla(orbit, true, QUAD_MIN_LOG_DC - 1, 2)).toBeNull();
    const short: PlainOrbit = { length: 5, x: orbit.x.subarray(0, 5), y: orbit.y.subarray(0, 5) };
    expect(buildQuadBla(short, true, -40, 2)).toBeNull();
  });
});
