import { z } from '../../schema/zod.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { depthField } from './fields.ts';
import type { LineSink, LineView } from '../../plugins/lineSink.ts';

export const sierpinskiTriangleSchema = z.strictObject({
  type: z.literal('sierpinskiTriangle'),
  depth: depthField(64),
});

/** Side of the outer triangle in world units (centered on the origin). */
export const TRIANGLE_SIDE = 2.3;

/**
 * The triangles left after `depth` removals of middle triangles, in view units. A triangle is drawn whole
 * once its middle hole would be under the cut-off (half its side < minSize): the holes below it are too small.
 */
function triangle(
  view: LineView,
  sink: LineSink,
  maxDepth: number,
  pts: readonly [number, number, number, number, number, number],
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  const [ax, ay, bx, by, cx, cy] = pts;
  if (!view.visible(Math.min(ax, bx, cx), Math.min(ay, by, cy), Math.max(ax, bx, cx), Math.max(ay, by, cy)))
    return;
  if (depth >= maxDepth || 0.5 * Math.hypot(bx - ax, by - ay) < view.minSize) {
    sink.polygon(pts, depth, branch, 0.5 * (t0 + t1));
    return;
  }
  const abx = 0.5 * (ax + bx);
  const aby = 0.5 * (ay + by);
  const bcx = 0.5 * (bx + cx);
  const bcy = 0.5 * (by + cy);
  const cax = 0.5 * (cx + ax);
  const cay = 0.5 * (cy + ay);
  const q = (t1 - t0) / 3;
  triangle(view, sink, maxDepth, [ax, ay, abx, aby, cax, cay], depth + 1, 0, t0, t0 + q);
  triangle(view, sink, maxDepth, [abx, aby, bx, by, bcx, bcy], depth + 1, 1, t0 + q, t0 + 2 * q);
  triangle(view, sink, maxDepth, [cax, cay, bcx, bcy, cx, cy], depth + 1, 2, t0 + 2 * q, t1);
}

export const sierpinskiTriangle: LineFractalPlugin<typeof sierpinskiTriangleSchema> = {
  id: 'sierpinskiTriangle',
  label: 'Sierpiński triangle',
  description: 'A triangle split into four, the middle one removed, again in each of the three left.',
  schema: sierpinskiTriangleSchema,
  interpolation: { depth: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'gradient',
  draw(p, view, sink) {
    const h = (TRIANGLE_SIDE * Math.sqrt(3)) / 2;
    const a = view.toView(-TRIANGLE_SIDE / 2, -h / 2);
    const b = view.toView(TRIANGLE_SIDE / 2, -h / 2);
    const c = view.toView(0, h / 2);
    triangle(view, sink, p.depth, [...a, ...b, ...c], 0, 0, 0, 1);
  },
};
