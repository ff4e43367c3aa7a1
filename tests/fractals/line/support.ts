import type { LineSink, LineView } from '../../../src/plugins/lineSink.ts';
import type { LineFractalPlugin } from '../../../src/plugins/types.ts';

export interface Recorded {
  segments: { x0: number; y0: number; x1: number; y1: number; depth: number; branch: number; t: number }[];
  polygons: { points: number[]; depth: number; branch: number; rgb: number | undefined }[];
  circles: { x: number; y: number; r: number; depth: number }[];
  dots: { x: number; y: number; branch: number }[];
}

/** A sink that keeps every primitive as plain data. */
export function recorder(): LineSink & { data: Recorded } {
  const data: Recorded = { segments: [], polygons: [], circles: [], dots: [] };
  return {
    data,
    segment: (x0, y0, x1, y1, depth, branch, t) =>
      void data.segments.push({ x0, y0, x1, y1, depth, branch, t }),
    polygon: (points, depth, branch, _t, rgb) =>
      void data.polygons.push({ points: [...points], depth, branch, rgb }),
    circle: (x, y, r, depth) => void data.circles.push({ x, y, r, depth }),
    dot: (x, y, _depth, branch) => void data.dots.push({ x, y, branch }),
  };
}

/** World coordinates unchanged (one unit per "pixel"), nothing culled, no size cut-off: the exact construction. */
export const exactView: LineView = {
  pixel: 1,
  left: -Infinity,
  right: Infinity,
  bottom: -Infinity,
  top: Infinity,
  minSize: 0,
  margin: 0,
  rotation: 0,
  toView: (x, y) => [x, y],
  vector: (x, y) => [x, y],
  length: (l) => l,
  visible: () => true,
  worldBounds: () => ({ minX: -2, minY: -2, maxX: 2, maxY: 2 }),
};

/** Draws a plugin with parameters given as document fields (defaults filled in by its schema). */
export function drawExact(
  plugin: LineFractalPlugin,
  fields: Record<string, unknown>,
  view: LineView = exactView,
): Recorded {
  const sink = recorder();
  plugin.draw(plugin.schema.parse({ type: plugin.id, ...fields }), view, sink);
  return sink.data;
}

export const segmentLength = (s: { x0: number; y0: number; x1: number; y1: number }) =>
  Math.hypot(s.x1 - s.x0, s.y1 - s.y0);

/** Shoelace area of a flat polygon. */
export function polygonArea(points: readonly number[]): number {
  let sum = 0;
  const n = points.length / 2;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    sum += points[2 * i]! * points[2 * j + 1]! - points[2 * j]! * points[2 * i + 1]!;
  }
  return Math.abs(sum) / 2;
}

/**
 * Box-counting dimension: the slope of log N(δ) against log(1/δ), N the number of grid boxes of side δ that
 * hold a sample point, fitted by least squares over the given box sides. The grid is offset so it does not line
 * up with the construction's own thirds or halves.
 */
export function boxDimension(
  points: readonly (readonly [number, number])[],
  sides: readonly number[],
): number {
  const xs: number[] = [];
  const ys: number[] = [];
  for (const side of sides) {
    const boxes = new Set<string>();
    for (const [x, y] of points)
      boxes.add(`${Math.floor((x + 0.1234567) / side)},${Math.floor((y + 0.7654321) / side)}`);
    xs.push(Math.log(1 / side));
    ys.push(Math.log(boxes.size));
  }
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length;
  const my = ys.reduce((a, b) => a + b, 0) / ys.length;
  let num = 0;
  let den = 0;
  xs.forEach((x, i) => {
    num += (x - mx) * (ys[i]! - my);
    den += (x - mx) ** 2;
  });
  return num / den;
}

/** Points every `step` along a segment (end points included). */
export function sampleSegment(
  s: { x0: number; y0: number; x1: number; y1: number },
  step: number,
): [number, number][] {
  const n = Math.max(1, Math.ceil(segmentLength(s) / step));
  return Array.from({ length: n + 1 }, (_, i) => [
    s.x0 + ((s.x1 - s.x0) * i) / n,
    s.y0 + ((s.y1 - s.y0) * i) / n,
  ]);
}
