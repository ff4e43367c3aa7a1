import { z } from '../../schema/zod.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { depthField } from './fields.ts';
import { parallelogramVisible } from './primitives.ts';
import { type LineSink, type LineView } from '../../plugins/lineSink.ts';

export const sierpinskiCarpetSchema = z.strictObject({
  type: z.literal('sierpinskiCarpet'),
  depth: depthField(64),
});

/** Side of the outer square in world units (centered on the origin). */
export const CARPET_SIDE = 2.2;

/**
 * Squares left after `depth` removals of middle ninths, as origin o and edge vectors e, f in view units
 * (a rotated view turns them). A square is drawn whole once its middle hole (a third of it) is under the cut-off.
 */
function carpet(
  view: LineView,
  sink: LineSink,
  maxDepth: number,
  ox: number,
  oy: number,
  ex: number,
  ey: number,
  fx: number,
  fy: number,
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  if (!parallelogramVisible(view, ox, oy, ex, ey, fx, fy)) return;
  if (depth >= maxDepth || Math.hypot(ex, ey) / 3 < view.minSize) {
    const square = [ox, oy, ox + ex, oy + ey, ox + ex + fx, oy + ey + fy, ox + fx, oy + fy];
    sink.polygon(square, depth, branch, 0.5 * (t0 + t1));
    return;
  }
  const q = (t1 - t0) / 8;
  let k = 0;
  for (let j = 0; j < 3; j++) {
    for (let i = 0; i < 3; i++) {
      if (i === 1 && j === 1) continue;
      const sx = ox + (i * ex + j * fx) / 3;
      const sy = oy + (i * ey + j * fy) / 3;
      carpet(
        view,
        sink,
        maxDepth,
        sx,
        sy,
        ex / 3,
        ey / 3,
        fx / 3,
        fy / 3,
        depth + 1,
        k,
        t0 + k * q,
        t0 + (k + 1) * q,
      );
      k++;
    }
  }
}

export const sierpinskiCarpet: LineFractalPlugin<typeof sierpinskiCarpetSchema> = {
  id: 'sierpinskiCarpet',
  label: 'Sierpiński carpet',
  description:
    'The Cantor set in two dimensions: a square in nine, the middle removed, again in the eight left.',
  schema: sierpinskiCarpetSchema,
  interpolation: { depth: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'gradient',
  draw(p, view, sink) {
    const s = CARPET_SIDE / 2;
    const [ox, oy] = view.toView(-s, -s);
    const [ex, ey] = view.vector(CARPET_SIDE, 0);
    const [fx, fy] = view.vector(0, CARPET_SIDE);
    carpet(view, sink, p.depth, ox, oy, ex, ey, fx, fy, 0, 0, 0, 1);
  },
};
