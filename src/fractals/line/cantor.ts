import { z } from '../../schema/zod.ts';
import { color, num } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { hexToRgb } from '../../core/color.ts';
import { cantorRule, checkKeep, depthField, keptParts } from './fields.ts';
import { parallelogramVisible } from './primitives.ts';
import { type LineSink, type LineView } from '../../plugins/lineSink.ts';

export const cantorSchema = z
  .strictObject({
    type: z.literal('cantor'),
    ...cantorRule,
    depth: depthField(6),
    /** the paper's threshold: segments this short (world units) are not split further */
    threshold: num(0).default(0),
    /** distance between rows, in world units (the paper's y + 1) */
    rowGap: num(0, 100).default(0.25),
    /** height of each bar in world units (0: hairlines) */
    thickness: num(0, 100).default(0.08),
    /** paint the removed parts between a bar and the row below (the paper's plan) */
    fillGaps: z.boolean().default(false),
    gapColor: color.default('#27344f'),
  })
  .superRefine(checkKeep);
export type CantorParams = z.output<typeof cantorSchema>;

/** World placement of the first bar: [-1.5, 1.5] at height 0.8, rows below it. */
export const CANTOR_ROOT = { x: -1.5, y: 0.8, length: 3 };

interface CantorFrame {
  readonly view: LineView;
  readonly sink: LineSink;
  readonly p: CantorParams;
  readonly parts: readonly number[];
  /** view-unit vectors: one row down, one bar thick */
  readonly gx: number;
  readonly gy: number;
  readonly tx: number;
  readonly ty: number;
  readonly threshold: number;
  readonly gapRgb: number;
}

/** Bar from (x, y) (its top left) along e, in view units. */
function bar(
  f: CantorFrame,
  x: number,
  y: number,
  ex: number,
  ey: number,
  depth: number,
  branch: number,
  t: number,
): void {
  if (f.tx === 0 && f.ty === 0) f.sink.segment(x, y, x + ex, y + ey, depth, branch, t);
  else
    f.sink.polygon(
      [x, y, x + ex, y + ey, x + ex + f.tx, y + ey + f.ty, x + f.tx, y + f.ty],
      depth,
      branch,
      t,
    );
}

function cantorBar(
  f: CantorFrame,
  x: number,
  y: number,
  ex: number,
  ey: number,
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  const rowsBelow = f.p.depth - depth;
  // Everything below this bar: the parallelogram spanned by e and the remaining rows (and a bar's thickness).
  const dx = f.gx * rowsBelow + f.tx;
  const dy = f.gy * rowsBelow + f.ty;
  if (!parallelogramVisible(f.view, x, y, ex, ey, dx, dy)) return;
  const t = 0.5 * (t0 + t1);
  bar(f, x, y, ex, ey, depth, branch, t);
  if (rowsBelow <= 0) return;
  const length = Math.hypot(ex, ey);
  const d = f.p.denominator;
  if (length <= f.threshold) return;
  if (length < f.view.minSize) {
    // Under half a pixel, all the dust below lies within this bar's width: one bar per row stands for it.
    for (let row = 1; row <= rowsBelow; row++)
      bar(f, x + row * f.gx, y + row * f.gy, ex, ey, depth + row, branch, t);
    return;
  }
  const q = (t1 - t0) / f.parts.length;
  f.parts.forEach((part, k) => {
    cantorBar(
      f,
      x + (part * ex) / d + f.gx,
      y + (part * ey) / d + f.gy,
      ex / d,
      ey / d,
      depth + 1,
      k,
      t0 + k * q,
      t0 + (k + 1) * q,
    );
  });
  if (f.p.fillGaps) {
    for (let part = 0; part < d; part++) {
      if (f.parts.includes(part)) continue;
      const ax = x + (part * ex) / d + f.tx;
      const ay = y + (part * ey) / d + f.ty;
      const bx = ax + ex / d;
      const by = ay + ey / d;
      const cx = x + ((part + 1) * ex) / d + f.gx;
      const cy = y + ((part + 1) * ey) / d + f.gy;
      f.sink.polygon([ax, ay, bx, by, cx, cy, cx - ex / d, cy - ey / d], depth, part, t, f.gapRgb);
    }
  }
}

export const cantor: LineFractalPlugin<typeof cantorSchema> = {
  id: 'cantor',
  label: 'Cantor set',
  description:
    'A bar, and below it the parts of it kept after removing the middle (of denominator parts), again.',
  schema: cantorSchema,
  interpolation: {
    denominator: 'step',
    keep: 'step',
    depth: 'step',
    threshold: 'linear',
    rowGap: 'linear',
    thickness: 'linear',
    fillGaps: 'step',
    gapColor: 'color',
  },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'solid',
  draw(p, view, sink) {
    const [x, y] = view.toView(CANTOR_ROOT.x, CANTOR_ROOT.y);
    const [ex, ey] = view.vector(CANTOR_ROOT.length, 0);
    const [gx, gy] = view.vector(0, -p.rowGap);
    const [tx, ty] = view.vector(0, -p.thickness);
    const [r, g, b] = hexToRgb(p.gapColor).map((c) => Math.round(c * 255)) as [number, number, number];
    const frame: CantorFrame = {
      view,
      sink,
      p,
      parts: keptParts(p.keep),
      gx,
      gy,
      tx,
      ty,
      threshold: view.length(p.threshold),
      gapRgb: (r << 16) | (g << 8) | b,
    };
    cantorBar(frame, x, y, ex, ey, 0, 0, 0, 1);
  },
};
