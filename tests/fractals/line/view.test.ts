import { describe, expect, it } from 'vitest';
import { apollonian } from '../../../src/fractals/line/apollonian.ts';
import { koch } from '../../../src/fractals/line/koch.ts';
import type { LineView } from '../../../src/fractals/line/primitives.ts';
import { sierpinskiTreePreset, tree } from '../../../src/fractals/line/tree.ts';
import { createLineView, decimalToDoubleDouble } from '../../../src/fractals/line/view.ts';
import type { LineFractalPlugin } from '../../../src/plugins/types.ts';
import { drawExact, sampleSegment, type Recorded } from './support.ts';

type Seg = { x0: number; y0: number; x1: number; y1: number };

/** Points of everything drawn (segments sampled every 0.1 px, circles every 0.1 px), in view units. */
function inkPoints(r: Recorded): [number, number][] {
  const pts: [number, number][] = [];
  for (const s of r.segments) pts.push(...sampleSegment(s, 0.1));
  for (const c of r.circles) {
    const n = Math.max(8, Math.ceil((2 * Math.PI * c.r) / 0.1));
    for (let i = 0; i < n; i++) pts.push([c.x + c.r * Math.cos((2 * Math.PI * i) / n), c.y + c.r * Math.sin((2 * Math.PI * i) / n)]);
  }
  return pts;
}

/** Largest distance from any point of `a` to the nearest point of `b` (grid-hashed; capped at `cell`). */
function oneSidedDistance(a: [number, number][], b: [number, number][], cell = 2): number {
  const grid = new Map<string, [number, number][]>();
  for (const p of b) {
    const key = `${Math.floor(p[0] / cell)},${Math.floor(p[1] / cell)}`;
    (grid.get(key) ?? grid.set(key, []).get(key)!).push(p);
  }
  let worst = 0;
  for (const [x, y] of a) {
    let best = cell;
    const gx = Math.floor(x / cell);
    const gy = Math.floor(y / cell);
    for (let i = -1; i <= 1; i++) {
      for (let j = -1; j <= 1; j++) {
        for (const q of grid.get(`${gx + i},${gy + j}`) ?? []) best = Math.min(best, Math.hypot(q[0] - x, q[1] - y));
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
    createLineView({ center: ['0.0004', '1.1496'], scale: '0.0025', rotation: 0.3 }, 640, 360, { minSize });

  it('matches the unbounded-depth drawing to within half a pixel (Koch snowflake, 1000× zoom)', () => {
    const coarse = inkPoints(drawIn(koch, {}, zoomed(0.5)));
    const fine = inkPoints(drawIn(koch, {}, zoomed(0.02)));
    const view = zoomed(0.5);
    const keep = (p: [number, number]) => inside(view, p[0], p[1], 4);
    expect(coarse.length).toBeGreaterThan(1000);
    expect(oneSidedDistance(fine.filter(keep), coarse)).toBeLessThan(0.5);
    expect(oneSidedDistance(coarse.filter(keep), fine)).toBeLessThan(0.5);
  });

  it('matches the unbounded-depth drawing for the Sierpiński tree and the Apollonian gasket', () => {
    const view = (minSize: number) => createLineView({ center: ['0.3', '-0.2'], scale: '0.05', rotation: 0 }, 320, 180, { minSize });
    for (const [plugin, fields] of [
      [tree, sierpinskiTreePreset],
      [apollonian, {}],
    ] as const) {
      const coarse = inkPoints(drawIn(plugin, fields, view(0.5)));
      const fine = inkPoints(drawIn(plugin, fields, view(0.05)));
      const keep = (p: [number, number]) => inside(view(0.5), p[0], p[1], 4);
      expect(coarse.length).toBeGreaterThan(500);
      expect(oneSidedDistance(fine.filter(keep), coarse)).toBeLessThan(0.5);
    }
  });

  it('culls only what cannot be seen', () => {
    const view = zoomed(0.5);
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
    const view = createLineView({ center: ['0.0000004', '1.1499996'], scale: '2.5e-6', rotation: 0 }, 1280, 720);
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
            best = Math.min(best, Math.max(Math.hypot(t.x0 - want.x0, t.y0 - want.y0), Math.hypot(t.x1 - want.x1, t.y1 - want.y1)));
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
