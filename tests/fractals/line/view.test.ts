import { describe, expect, it } from 'vitest';
import { apollonian } from '../../../src/fractals/line/apollonian.ts';
import { koch } from '../../../src/fractals/line/koch.ts';
import type { LineView } from '../../../src/plugins/lineSink.ts';
import { sierpinskiTreePreset, tree } from '../../../src/fractals/line/tree.ts';
import { createLineView, decimalToDoubleDouble } from '../../../src/fractals/line/view.ts';
import type { LineFractalPlugin } from '../../../src/plugins/types.ts';
import { drawExact, sampleSegment, type Recorded } from './support.ts';

type Seg = { x0: number; y0: number; x1: number; y1: number };

/** Points of everything drawn (segments and circles sampled every 0.2 px), in view units, flat [x, y, ...]. */
function inkPoints(r: Recorded): number[] {
  const pts: number[] = [];
  for (const s of r.segments) for (const [x, y] of sampleSegment(s, 0.2)) pts.push(x, y);
  for (const c of r.circles) {
    const n = Math.max(8, Math.ceil((2 * Math.PI * c.r) / 0.2));
    for (let i = 0; i < n; i++)
      pts.push(c.x + c.r * Math.cos((2 * Math.PI * i) / n), c.y + c.r * Math.sin((2 * Math.PI * i) / n));
  }
  return pts;
}

/** Largest distance from a point of `a` (kept by `keep`) to the nearest point of `b`, grid-hashed, capped at 2 px. */
function oneSidedDistance(a: number[], b: number[], keep: (x: number, y: number) => boolean): number {
  const cell = 2;
  const key = (gx: number, gy: number) => gx * 1_000_003 + gy;
  const grid = new Map<number, number[]>();
  for (let i = 0; i < b.length; i += 2) {
    const k = key(Math.floor(b[i]! / cell), Math.floor(b[i + 1]! / cell));
    let list = grid.get(k);
    if (!list) grid.set(k, (list = []));
    list.push(b[i]!, b[i + 1]!);
  }
  let worst = 0;
  for (let p = 0; p < a.length; p += 2) {
    const x = a[p]!;
    const y = a[p + 1]!;
    if (!keep(x, y)) continue;
    let best = cell;
    const gx = Math.floor(x / cell);
    const gy = Math.floor(y / cell);
    for (let i = -1; i <= 1; i++) {
      for (let j = -1; j <= 1; j++) {
        const list = grid.get(key(gx + i, gy + j));
        if (!list) continue;
        for (let q = 0; q < list.length; q += 2)
          best = Math.min(best, Math.hypot(list[q]! - x, list[q + 1]! - y));
      }
    }
    worst = Math.max(worst, best);
  }
  return worst;
}

const inside = (view: LineView, x: number, y: number, pad = 0) =>
  x >= view.left + pad && x <= view.right - pad && y >= view.bottom + pad && y <= view.top - pad;

function drawIn(plugin: LineFractalPlugin, fields: Record<string, unknown>, view: LineView): Recorded {
  return drawExact(plugin, fields, view);
}

describe('decimal centers as double-doubles', () => {
  it('keeps the digits a double drops', () => {
    const [hi, lo] = decimalToDoubleDouble('0.1');
    expect(hi).toBe(0.1);
    // 0.1 as a double is 0.1000000000000000055511151231257827…
    expect(lo).toBeCloseTo(-5.551115123125783e-18, 30);
    const [h2, l2] = decimalToDoubleDouble('1.150000000000035000000000000001');
    expect(h2).toBe(1.150000000000035);
    expect(Math.abs(l2)).toBeLessThan(2 ** -52);
    expect(decimalToDoubleDouble('-3e-300')).toEqual([-3e-300, expect.any(Number)]);
    expect(decimalToDoubleDouble('0')).toEqual([0, 0]);
  });
});

describe('view-bounded recursion', () => {
  const zoomed = (minSize: number) =>
    createLineView({ center: ['0.0004', '1.1496'], scale: '0.0025', rotation: 0.3 }, 320, 180, { minSize });

  it('matches the unbounded-depth drawing to within half a pixel (Koch snowflake, 1000× zoom)', () => {
    const coarse = inkPoints(drawIn(koch, {}, zoomed(0.5)));
    const fine = inkPoints(drawIn(koch, {}, zoomed(0.1)));
    const view = zoomed(0.5);
    const keep = (x: number, y: number) => inside(view, x, y, 4);
    expect(coarse.length).toBeGreaterThan(1000);
    expect(oneSidedDistance(fine, coarse, keep)).toBeLessThan(0.5);
    expect(oneSidedDistance(coarse, fine, keep)).toBeLessThan(0.5);
  });

  it('matches the unbounded-depth drawing for the Sierpiński tree and the Apollonian gasket', () => {
    const view = (minSize: number) =>
      createLineView({ center: ['-0.3', '-0.7'], scale: '0.2', rotation: 0 }, 320, 180, { minSize });
    for (const [plugin, fields] of [
      [tree, sierpinskiTreePreset],
      [apollonian, {}],
    ] as const) {
      const coarse = inkPoints(drawIn(plugin, fields, view(0.5)));
      const fine = inkPoints(drawIn(plugin, fields, view(0.1)));
      const box = view(0.5);
      const keep = (x: number, y: number) => inside(box, x, y, 4);
      expect(coarse.length).toBeGreaterThan(1000);
      expect(oneSidedDistance(fine, coarse, keep)).toBeLessThan(0.5);
    }
  });

  it('culls only what cannot be seen', () => {
    const view = createLineView({ center: ['0.0004', '1.1496'], scale: '0.25', rotation: 0.3 }, 640, 360);
    const everywhere: LineView = { ...view, visible: () => true };
    const key = (s: Seg) => [s.x0, s.y0, s.x1, s.y1].map((v) => v.toFixed(6)).join();
    const culled = new Set(drawIn(koch, {}, view).segments.map(key));
    const all = drawIn(koch, {}, everywhere).segments;
    const seen = all.filter((s) => inside(view, s.x0, s.y0) || inside(view, s.x1, s.y1));
    expect(seen.length).toBeGreaterThan(1000);
    for (const s of seen) expect(culled.has(key(s))).toBe(true);
    expect(culled.size).toBeLessThan(all.length / 10);
  });

  it('draws a million-fold zoom into the snowflake with a bounded number of pieces', () => {
    const view = createLineView(
      { center: ['0.0000004', '1.1499996'], scale: '2.5e-6', rotation: 0 },
      1280,
      720,
    );
    const { segments } = drawIn(koch, {}, view);
    expect(segments.length).toBeGreaterThan(1000);
    expect(segments.length).toBeLessThan(200_000);
  });

  it('keeps geometry still at 1e12 zoom: a pan by 7 pixels moves every piece by 7 pixels', () => {
    // pixel = 3.6e-12 / 720 = 5e-15 exactly, so the pan is an exact decimal
    const at = (cy: string) => createLineView({ center: ['0', cy], scale: '3.6e-12', rotation: 0 }, 720, 720);
    const a = drawIn(koch, {}, at('1.15')).segments;
    const b = drawIn(koch, {}, at('1.150000000000035')).segments;
    expect(a.length).toBeGreaterThan(500);
    const grid = new Map<string, Seg[]>();
    for (const s of b) {
      const k = `${Math.round(s.x0)},${Math.round(s.y0)}`;
      (grid.get(k) ?? grid.set(k, []).get(k)!).push(s);
    }
    let worst = 0;
    let matched = 0;
    for (const s of a) {
      if (Math.abs(s.x0) > 300 || Math.abs(s.y0) > 300) continue;
      const want = { x0: s.x0, y0: s.y0 - 7, x1: s.x1, y1: s.y1 - 7 };
      let best = Infinity;
      for (let i = -1; i <= 1; i++) {
        for (let j = -1; j <= 1; j++) {
          for (const t of grid.get(`${Math.round(want.x0) + i},${Math.round(want.y0) + j}`) ?? []) {
            best = Math.min(
              best,
              Math.max(
                Math.hypot(t.x0 - want.x0, t.y0 - want.y0),
                Math.hypot(t.x1 - want.x1, t.y1 - want.y1),
              ),
            );
          }
        }
      }
      worst = Math.max(worst, best);
      matched++;
    }
    expect(matched).toBeGreaterThan(500);
    expect(worst).toBeLessThan(0.1);
  });
});
