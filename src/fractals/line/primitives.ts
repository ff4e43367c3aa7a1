import type { LineView } from '../../plugins/lineSink.ts';
/**
 * Whether the parallelogram at (ox, oy) spanned by edges e and f can reach into the view: its bounding box is
 * the origin plus the negative and positive parts of both edges (no corner list to allocate per recursion).
 */
export function parallelogramVisible(
  view: LineView,
  ox: number,
  oy: number,
  ex: number,
  ey: number,
  fx: number,
  fy: number,
): boolean {
  return view.visible(
    ox + Math.min(0, ex) + Math.min(0, fx),
    oy + Math.min(0, ey) + Math.min(0, fy),
    ox + Math.max(0, ex) + Math.max(0, fx),
    oy + Math.max(0, ey) + Math.max(0, fy),
  );
}
