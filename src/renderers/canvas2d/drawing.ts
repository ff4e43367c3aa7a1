import type { LineSink, LineView } from '../../plugins/lineSink.ts';
import type { LineStyle } from '../../plugins/types.ts';

/** Strokes of one color and width, as flat [x0, y0, x1, y1, ...] in canvas pixels. */
export interface StrokeBatch {
  readonly rgb: number;
  readonly width: number;
  readonly segments: Float64Array;
}

/** Filled polygons of one color: flat points and the number of points of each polygon. */
export interface FillBatch {
  readonly rgb: number;
  readonly points: Float64Array;
  readonly counts: readonly number[];
}

/** Circles ([x, y, r]) or dots ([x, y]) of one color. */
export interface PointBatch {
  readonly rgb: number;
  readonly values: Float64Array;
}

/** A growable Float64Array: millions of coordinates without boxed numbers or garbage. */
class FloatList {
  data = new Float64Array(256);
  length = 0;
  reserve(n: number): void {
    if (this.length + n <= this.data.length) return;
    let size = this.data.length * 2;
    while (size < this.length + n) size *= 2;
    const next = new Float64Array(size);
    next.set(this.data.subarray(0, this.length));
    this.data = next;
  }
  push2(a: number, b: number): void {
    this.reserve(2);
    this.data[this.length++] = a;
    this.data[this.length++] = b;
  }
  push3(a: number, b: number, c: number): void {
    this.reserve(3);
    this.data[this.length++] = a;
    this.data[this.length++] = b;
    this.data[this.length++] = c;
  }
  push4(a: number, b: number, c: number, d: number): void {
    this.reserve(4);
    this.data[this.length++] = a;
    this.data[this.length++] = b;
    this.data[this.length++] = c;
    this.data[this.length++] = d;
  }
  view(): Float64Array {
    return this.data.subarray(0, this.length);
  }
}

interface Batch {
  readonly rgb: number;
  readonly width: number;
  readonly values: FloatList;
  readonly counts: number[];
}

function batchOf(map: Map<number, Batch>, key: number, rgb: number, width: number): Batch {
  let batch = map.get(key);
  if (!batch) map.set(key, (batch = { rgb, width, values: new FloatList(), counts: [] }));
  return batch;
}

/**
 * A line fractal's primitives for one image (or one tile of it), clipped to it, batched by color and width
 * so a canvas draws each batch as one path. Canvas and SVG output both read this.
 */
export interface Drawing {
  readonly width: number;
  readonly height: number;
  readonly background: number;
  /** stroke width of circles (pixels) */
  readonly lineWidth: number;
  readonly fills: FillBatch[];
  readonly strokes: StrokeBatch[];
  readonly circles: PointBatch[];
  readonly dots: PointBatch[];
  /** primitives kept, by kind (after culling and clipping) */
  readonly counts: { segments: number; polygons: number; circles: number; dots: number };
}

/** Circles larger than this (pixels) are drawn as their visible arc, a polyline, to stay exact in float32. */
const ARC_AS_POLYLINE = 2e4;

/** Stroke widths are batched at quarter pixels. */
const quantizeWidth = (w: number) => Math.round(w * 4) / 4;

/**
 * Collects primitives from a fractal into a Drawing. `lineWidth` (pixels) is the method's stroke width and
 * the thinnest a tapered branch may get.
 */
export class DrawingBuilder implements LineSink {
  readonly #view: LineView;
  readonly #style: LineStyle;
  readonly #lineWidth: number;
  readonly #strokes = new Map<number, Batch>();
  readonly #fills = new Map<number, Batch>();
  readonly #circles = new Map<number, Batch>();
  readonly #dots = new Map<number, Batch>();
  /** the batch of the previous segment: consecutive segments mostly share it */
  #lastKey = -1;
  #lastStroke: Batch | undefined;
  readonly #counts = { segments: 0, polygons: 0, circles: 0, dots: 0 };
  /** clip rectangle in canvas pixels */
  readonly #minX: number;
  readonly #minY: number;
  readonly #maxX: number;
  readonly #maxY: number;

  constructor(view: LineView, style: LineStyle, lineWidth: number) {
    this.#view = view;
    this.#style = style;
    this.#lineWidth = lineWidth;
    const pad = view.margin + lineWidth;
    this.#minX = -pad;
    this.#minY = -pad;
    this.#maxX = view.right - view.left + pad;
    this.#maxY = view.top - view.bottom + pad;
  }

  segment(
    x0: number,
    y0: number,
    x1: number,
    y1: number,
    depth: number,
    branch: number,
    t: number,
    width?: number,
  ): void {
    const v = this.#view;
    const w = quantizeWidth(Math.max(this.#lineWidth, width ?? 0));
    this.#addSegment(
      x0 - v.left,
      v.top - y0,
      x1 - v.left,
      v.top - y1,
      this.#style.color(depth, branch, t),
      w,
    );
  }

  polygon(points: readonly number[], depth: number, branch: number, t: number, rgb?: number): void {
    const { left, top } = this.#view;
    const color = rgb ?? this.#style.color(depth, branch, t);
    const batch = batchOf(this.#fills, color, color, 0);
    const list = batch.values;
    let inside = true;
    for (let i = 0; i + 1 < points.length; i += 2) {
      const x = points[i]! - left;
      const y = top - points[i + 1]!;
      if (x < this.#minX || x > this.#maxX || y < this.#minY || y > this.#maxY) inside = false;
    }
    if (inside) {
      list.reserve(points.length);
      for (let i = 0; i + 1 < points.length; i += 2) {
        list.data[list.length++] = points[i]! - left;
        list.data[list.length++] = top - points[i + 1]!;
      }
      batch.counts.push(points.length >> 1);
    } else {
      const local: number[] = [];
      for (let i = 0; i + 1 < points.length; i += 2) local.push(points[i]! - left, top - points[i + 1]!);
      const clipped = clipPolygon(local, this.#minX, this.#minY, this.#maxX, this.#maxY);
      if (clipped.length < 6) return;
      list.reserve(clipped.length);
      for (const c of clipped) list.data[list.length++] = c;
      batch.counts.push(clipped.length >> 1);
    }
    this.#counts.polygons++;
  }

  circle(x: number, y: number, r: number, depth: number, branch: number, t: number): void {
    const v = this.#view;
    const cx = x - v.left;
    const cy = v.top - y;
    const color = this.#style.color(depth, branch, t);
    // A view wholly inside the circle shows none of it.
    const far = Math.max(
      Math.hypot(cx - this.#minX, cy - this.#minY),
      Math.hypot(cx - this.#maxX, cy - this.#minY),
    );
    const farther = Math.max(
      far,
      Math.hypot(cx - this.#minX, cy - this.#maxY),
      Math.hypot(cx - this.#maxX, cy - this.#maxY),
    );
    if (farther < r) return;
    if (r > ARC_AS_POLYLINE) {
      this.#arcPolyline(cx, cy, r, color);
      return;
    }
    batchOf(this.#circles, color, color, this.#lineWidth).values.push3(cx, cy, r);
    this.#counts.circles++;
  }

  dot(x: number, y: number, depth: number, branch: number, t: number): void {
    const v = this.#view;
    const color = this.#style.color(depth, branch, t);
    batchOf(this.#dots, color, color, 0).values.push2(x - v.left, v.top - y);
    this.#counts.dots++;
  }

  build(): Drawing {
    return {
      width: this.#view.right - this.#view.left,
      height: this.#view.top - this.#view.bottom,
      background: this.#style.background,
      lineWidth: this.#lineWidth,
      fills: [...this.#fills.values()].map((b) => ({
        rgb: b.rgb,
        points: b.values.view(),
        counts: b.counts,
      })),
      strokes: [...this.#strokes.values()].map((b) => ({
        rgb: b.rgb,
        width: b.width,
        segments: b.values.view(),
      })),
      circles: [...this.#circles.values()].map((b) => ({ rgb: b.rgb, values: b.values.view() })),
      dots: [...this.#dots.values()].map((b) => ({ rgb: b.rgb, values: b.values.view() })),
      counts: { ...this.#counts },
    };
  }

  #addSegment(x0: number, y0: number, x1: number, y1: number, rgb: number, width: number): void {
    const minX = this.#minX;
    const minY = this.#minY;
    const maxX = this.#maxX;
    const maxY = this.#maxY;
    const inside =
      x0 >= minX &&
      x0 <= maxX &&
      y0 >= minY &&
      y0 <= maxY &&
      x1 >= minX &&
      x1 <= maxX &&
      y1 >= minY &&
      y1 <= maxY;
    const key = rgb + 0x1000000 * Math.round(width * 4);
    let batch = this.#lastStroke;
    if (key !== this.#lastKey || !batch) {
      batch = batchOf(this.#strokes, key, rgb, width);
      this.#lastKey = key;
      this.#lastStroke = batch;
    }
    if (inside) {
      batch.values.push4(x0, y0, x1, y1);
    } else {
      const clipped = clipSegment(x0, y0, x1, y1, minX, minY, maxX, maxY);
      if (!clipped) return;
      batch.values.push4(clipped[0], clipped[1], clipped[2], clipped[3]);
    }
    this.#counts.segments++;
  }

  /** The part of a huge circle near the image, as segments short enough to stay within 0.05 px of the arc. */
  #arcPolyline(cx: number, cy: number, r: number, rgb: number): void {
    const corners = [
      [this.#minX, this.#minY],
      [this.#maxX, this.#minY],
      [this.#minX, this.#maxY],
      [this.#maxX, this.#maxY],
    ] as const;
    const inside = cx >= this.#minX && cx <= this.#maxX && cy >= this.#minY && cy <= this.#maxY;
    let a0 = 0;
    let a1 = 2 * Math.PI;
    if (!inside) {
      // The rectangle lies within an angle of less than π seen from outside it; unwrap around its middle.
      const mid = Math.atan2((this.#minY + this.#maxY) / 2 - cy, (this.#minX + this.#maxX) / 2 - cx);
      const angles = corners.map(([x, y]) => mid + wrap(Math.atan2(y - cy, x - cx) - mid));
      a0 = Math.min(...angles);
      a1 = Math.max(...angles);
    }
    const step = 2 * Math.sqrt((2 * 0.05) / r);
    const n = Math.max(1, Math.ceil((a1 - a0) / step));
    const width = quantizeWidth(this.#lineWidth);
    let px = cx + r * Math.cos(a0);
    let py = cy + r * Math.sin(a0);
    for (let i = 1; i <= n; i++) {
      const a = a0 + ((a1 - a0) * i) / n;
      const qx = cx + r * Math.cos(a);
      const qy = cy + r * Math.sin(a);
      this.#addSegment(px, py, qx, qy, rgb, width);
      px = qx;
      py = qy;
    }
  }
}

function wrap(a: number): number {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

/** Liang–Barsky: the part of a segment inside the rectangle, or null. */
export function clipSegment(
  x0: number,
  y0: number,
  x1: number,
  y1: number,
  minX: number,
  minY: number,
  maxX: number,
  maxY: number,
): [number, number, number, number] | null {
  if (
    x0 >= minX &&
    x0 <= maxX &&
    y0 >= minY &&
    y0 <= maxY &&
    x1 >= minX &&
    x1 <= maxX &&
    y1 >= minY &&
    y1 <= maxY
  ) {
    return [x0, y0, x1, y1];
  }
  const dx = x1 - x0;
  const dy = y1 - y0;
  let t0 = 0;
  let t1 = 1;
  const edges: [number, number][] = [
    [-dx, x0 - minX],
    [dx, maxX - x0],
    [-dy, y0 - minY],
    [dy, maxY - y0],
  ];
  for (const [p, q] of edges) {
    if (p === 0) {
      if (q < 0) return null;
      continue;
    }
    const r = q / p;
    if (p < 0) {
      if (r > t1) return null;
      if (r > t0) t0 = r;
    } else {
      if (r < t0) return null;
      if (r < t1) t1 = r;
    }
  }
  return [x0 + t0 * dx, y0 + t0 * dy, x0 + t1 * dx, y0 + t1 * dy];
}

/** Sutherland–Hodgman: a polygon (flat points) clipped to the rectangle; unchanged when wholly inside. */
export function clipPolygon(
  points: number[],
  minX: number,
  minY: number,
  maxX: number,
  maxY: number,
): number[] {
  let inside = true;
  for (let i = 0; i < points.length; i += 2) {
    const x = points[i]!;
    const y = points[i + 1]!;
    if (x < minX || x > maxX || y < minY || y > maxY) {
      inside = false;
      break;
    }
  }
  if (inside) return points;
  const planes: [(x: number, y: number) => number][] = [
    [(x) => x - minX],
    [(x) => maxX - x],
    [(_x, y) => y - minY],
    [(_x, y) => maxY - y],
  ];
  let out = points;
  for (const [distance] of planes) {
    const input = out;
    out = [];
    const n = input.length / 2;
    for (let i = 0; i < n; i++) {
      const ax = input[2 * i]!;
      const ay = input[2 * i + 1]!;
      const j = (i + 1) % n;
      const bx = input[2 * j]!;
      const by = input[2 * j + 1]!;
      const da = distance(ax, ay);
      const db = distance(bx, by);
      if (da >= 0) out.push(ax, ay);
      if (da >= 0 !== db >= 0) {
        const s = da / (da - db);
        out.push(ax + s * (bx - ax), ay + s * (by - ay));
      }
    }
    if (out.length < 6) return [];
  }
  return out;
}
