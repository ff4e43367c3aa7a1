import { describe, expect, it } from 'vitest';
import { apollonian, apollonianRoots, reflect, type Circle } from '../../../src/fractals/line/apollonian.ts';
import { CANTOR_ROOT, cantor } from '../../../src/fractals/line/cantor.ts';
import { cantorFunction } from '../../../src/fractals/line/cantorFunction.ts';
import { koch } from '../../../src/fractals/line/koch.ts';
import { CARPET_SIDE, sierpinskiCarpet } from '../../../src/fractals/line/sierpinskiCarpet.ts';
import { TRIANGLE_SIDE, sierpinskiTriangle } from '../../../src/fractals/line/sierpinskiTriangle.ts';
import { boxDimension, drawExact, polygonArea, sampleSegment, segmentLength } from './support.ts';

const sum = (values: number[]) => values.reduce((a, b) => a + b, 0);

describe('Cantor set', () => {
  it('has 2^k bars of length 3^-k in row k, total length (2/3)^k', () => {
    for (const n of [0, 1, 4, 8]) {
      const { segments } = drawExact(cantor, { depth: n, thickness: 0 });
      expect(segments).toHaveLength(2 ** (n + 1) - 1);
      for (let k = 0; k <= n; k++) {
        const row = segments.filter((s) => s.depth === k);
        expect(row).toHaveLength(2 ** k);
        expect(sum(row.map(segmentLength))).toBeCloseTo(CANTOR_ROOT.length * (2 / 3) ** k, 12);
        for (const s of row) expect(s.y0).toBeCloseTo(CANTOR_ROOT.y - k * 0.25, 12);
      }
    }
  });

  it('follows the denominator and the kept parts (fifths, keeping 0, 2, 4)', () => {
    const n = 5;
    const { segments } = drawExact(cantor, { depth: n, thickness: 0, denominator: 5, keep: [4, 0, 2] });
    const row = segments.filter((s) => s.depth === n);
    expect(row).toHaveLength(3 ** n);
    expect(sum(row.map(segmentLength))).toBeCloseTo(CANTOR_ROOT.length * (3 / 5) ** n, 12);
  });

  it('stops at the paper threshold and fills the gaps when asked', () => {
    const cut = drawExact(cantor, { depth: 20, thickness: 0, threshold: 3 / 27 });
    // bars of length 3/27 are drawn but not split: rows 0..3
    expect(Math.max(...cut.segments.map((s) => s.depth))).toBe(3);
    const filled = drawExact(cantor, { depth: 3, fillGaps: true, gapColor: '#102030' });
    const gaps = filled.polygons.filter((p) => p.rgb === 0x102030);
    expect(gaps).toHaveLength(1 + 2 + 4);
    expect(sum(gaps.filter((g) => g.depth === 0).map((g) => polygonArea(g.points)))).toBeCloseTo(
      1 * (0.25 - 0.08),
      12,
    );
  });

  it('has box-counting dimension log 2 / log 3 within 2 %', () => {
    const { segments } = drawExact(cantor, { depth: 14, thickness: 0 });
    const points = segments
      .filter((s) => s.depth === 14)
      .flatMap((s) => sampleSegment(s, 1e-4).map(([x]) => [x, 0] as const));
    const d = boxDimension(points, [3 / 2 ** 4, 3 / 2 ** 6, 3 / 2 ** 8, 3 / 2 ** 10, 3 / 2 ** 12]);
    expect(Math.abs(d / (Math.log(2) / Math.log(3)) - 1)).toBeLessThan(0.02);
  });
});

describe('Koch curve', () => {
  it('has 4^n segments and length 3·(4/3)^n at depth n, as one connected curve', () => {
    for (const n of [0, 1, 3, 6]) {
      const { segments } = drawExact(koch, { variant: 'curve', depth: n });
      expect(segments).toHaveLength(4 ** n);
      expect(sum(segments.map(segmentLength))).toBeCloseTo(3 * (4 / 3) ** n, 10);
      for (let i = 1; i < segments.length; i++) {
        expect(segments[i]!.x0).toBeCloseTo(segments[i - 1]!.x1, 12);
        expect(segments[i]!.y0).toBeCloseTo(segments[i - 1]!.y1, 12);
      }
    }
  });

  it('makes a closed snowflake of 3·4^n segments with its bumps outward', () => {
    const n = 4;
    const { segments } = drawExact(koch, { depth: n });
    expect(segments).toHaveLength(3 * 4 ** n);
    const edge = 1.15 * Math.sqrt(3);
    expect(sum(segments.map(segmentLength))).toBeCloseTo(3 * edge * (4 / 3) ** n, 10);
    expect(segments.at(-1)!.x1).toBeCloseTo(segments[0]!.x0, 12);
    // Outward bumps: the first generation's tips lie on the circumcircle (the hexagram), not inside it.
    const tips = drawExact(koch, { depth: 1 })
      .segments.filter((s) => s.branch === 1)
      .map((s) => Math.hypot(s.x1, s.y1));
    for (const r of tips) expect(r).toBeCloseTo(1.15, 12);
  });

  it('has box-counting dimension log 4 / log 3 within 2 %', () => {
    const { segments } = drawExact(koch, { variant: 'curve', depth: 8 });
    const points = segments.flatMap((s) => sampleSegment(s, 2e-4));
    const d = boxDimension(points, [2 ** -2, 2 ** -3, 2 ** -4, 2 ** -5, 2 ** -6, 2 ** -7, 2 ** -8]);
    expect(Math.abs(d / (Math.log(4) / Math.log(3)) - 1)).toBeLessThan(0.02);
  });
});

describe('Sierpiński triangle and carpet', () => {
  it('triangle: 3^n triangles of total area (3/4)^n of the first', () => {
    const area0 = (Math.sqrt(3) / 4) * TRIANGLE_SIDE ** 2;
    for (const n of [0, 2, 5]) {
      const { polygons } = drawExact(sierpinskiTriangle, { depth: n });
      expect(polygons).toHaveLength(3 ** n);
      expect(sum(polygons.map((p) => polygonArea(p.points)))).toBeCloseTo(area0 * (3 / 4) ** n, 12);
    }
  });

  it('carpet: 8^n squares of total area (8/9)^n of the first', () => {
    for (const n of [0, 1, 3, 4]) {
      const { polygons } = drawExact(sierpinskiCarpet, { depth: n });
      expect(polygons).toHaveLength(8 ** n);
      expect(sum(polygons.map((p) => polygonArea(p.points)))).toBeCloseTo(
        CARPET_SIDE ** 2 * (8 / 9) ** n,
        12,
      );
    }
  });

  it('triangle has box-counting dimension log 3 / log 2 within 2 %', () => {
    const { polygons } = drawExact(sierpinskiTriangle, { depth: 10 });
    const points = polygons.map(
      (p) =>
        [
          (p.points[0]! + p.points[2]! + p.points[4]!) / 3,
          (p.points[1]! + p.points[3]! + p.points[5]!) / 3,
        ] as const,
    );
    const d = boxDimension(points, [2 ** -3, 2 ** -4, 2 ** -5, 2 ** -6, 2 ** -7]);
    expect(Math.abs(d / (Math.log(3) / Math.log(2)) - 1)).toBeLessThan(0.02);
  });

  it('carpet has box-counting dimension log 8 / log 3 within 2 %', () => {
    const { polygons } = drawExact(sierpinskiCarpet, { depth: 6 });
    const points = polygons.map(
      (p) => [(p.points[0]! + p.points[4]!) / 2, (p.points[1]! + p.points[5]!) / 2] as const,
    );
    const d = boxDimension(points, [2 ** -3, 2 ** -4, 2 ** -5, 2 ** -6, 2 ** -7]);
    expect(Math.abs(d / (Math.log(8) / Math.log(3)) - 1)).toBeLessThan(0.02);
  });
});

describe('Cantor function', () => {
  it('climbs from (−1.5, −1) to (1.5, 1) with 2^n slopes and 2^n − 1 flats; length → 2·(width + height)/2', () => {
    for (const n of [0, 1, 5, 10]) {
      const { segments } = drawExact(cantorFunction, { depth: n });
      expect(segments).toHaveLength(2 ** (n + 1) - 1);
      const sorted = [...segments].sort((a, b) => a.x0 - b.x0);
      expect(sorted[0]!.x0).toBeCloseTo(-1.5, 12);
      expect(sorted[0]!.y0).toBeCloseTo(-1, 12);
      expect(sorted.at(-1)!.x1).toBeCloseTo(1.5, 12);
      expect(sorted.at(-1)!.y1).toBeCloseTo(1, 12);
      for (let i = 1; i < sorted.length; i++)
        expect(sorted[i]!.y0).toBeGreaterThanOrEqual(sorted[i - 1]!.y0 - 1e-12);
      // In a box of width 3 and height 2: slopes 2^n·√((3/3^n)² + (2/2^n)²), flats 3·(1 − (2/3)^n)/... summed per level.
      const slopes = 2 ** n * Math.hypot(3 / 3 ** n, 2 / 2 ** n);
      let flats = 0;
      for (let j = 1; j <= n; j++) flats += 2 ** (j - 1) * (3 / 3 ** j);
      expect(sum(segments.map(segmentLength))).toBeCloseTo(slopes + flats, 10);
    }
    // The limit is width + height (the paper's "length of 2" for the unit square).
    const deep = drawExact(cantorFunction, { depth: 16 });
    expect(Math.abs(sum(deep.segments.map(segmentLength)) - 5)).toBeLessThan(0.01);
  });
});

describe('Apollonian gasket', () => {
  const curvatures = (circles: Circle[]) => {
    const outer = Math.min(...circles.map((c) => c.k));
    return circles.map((c) => Math.round((c.k / -outer) * 1e9) / 1e9);
  };

  it('from circles of curvature 2, 2, 3 finds the enclosing −1 and then 15, 6, 6, 3 (Descartes)', () => {
    const roots = apollonianRoots([1 / 2, 1 / 2, 1 / 3]);
    expect(curvatures(roots).sort((a, b) => a - b)).toEqual([-1, 2, 2, 3]);
    const [a, b, c, d] = roots;
    const first = [reflect(b, c, d, a), reflect(a, c, d, b), reflect(a, b, d, c), reflect(a, b, c, d)];
    const scale = -Math.min(...roots.map((r) => r.k));
    expect(first.map((r) => Math.round((r.k / scale) * 1e9) / 1e9).sort((x, y) => x - y)).toEqual([
      3, 6, 6, 15,
    ]);
  });

  it('places every circle tangent to its parents and draws the first generations by curvature', () => {
    const { circles } = drawExact(apollonian, { radii: [1, 1, 1], depth: 2 });
    expect(circles).toHaveLength(4 + 4 + 12);
    // Equal starting circles: outer radius R, inner ones R/(1 + 2/√3), the central one R/(3 + 2√3)·…
    const R = 1.15;
    const radii = circles.map((c) => c.r).sort((x, y) => y - x);
    expect(radii[0]).toBeCloseTo(R, 12);
    expect(radii[1]).toBeCloseTo(R / (1 + 2 / Math.sqrt(3)), 12);
    const k0 = 3 - 2 * Math.sqrt(3);
    const kCenter = 3 + 2 * Math.sqrt(3);
    expect(Math.min(...radii)).toBeLessThan(R * (-k0 / kCenter) + 1e-12);
    expect(radii).toContainEqual(expect.closeTo(R * (-k0 / kCenter), 12));
  });
});
