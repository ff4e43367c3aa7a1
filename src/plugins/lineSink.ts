/** The plugin API of line fractals: what they draw into. */

/**
 * What a line fractal emits: primitives in view units (pixels, relative to the view center, y up), so deep
 * views keep their precision (nothing is ever expressed in absolute coordinates at pixel scale). The drawing
 * layer maps them to canvas or SVG coordinates and colors them through the line coloring.
 *
 * Every primitive carries the coloring inputs:
 * - `depth`: recursion level (0 for the first generation),
 * - `branch`: index of the piece among its siblings (for the chaos game, the vertex it jumped to),
 * - `t`: position along the curve or through the recursion, in [0, 1].
 */
export interface LineSink {
  /** A stroked segment; `width` in pixels overrides the method's line width (tree branches). */
  segment(
    x0: number,
    y0: number,
    x1: number,
    y1: number,
    depth: number,
    branch: number,
    t: number,
    width?: number,
  ): void;
  /** A filled polygon, flat [x0, y0, x1, y1, ...]; `rgb` (0xRRGGBB) overrides the coloring (Cantor gaps). */
  polygon(points: readonly number[], depth: number, branch: number, t: number, rgb?: number): void;
  /** A stroked circle. */
  circle(x: number, y: number, r: number, depth: number, branch: number, t: number): void;
  /** A filled pixel-sized square centered at (x, y). */
  dot(x: number, y: number, depth: number, branch: number, t: number): void;
}

/**
 * The view a fractal draws into, in view units: one unit is one pixel, (0, 0) the view center, v up.
 * `toView` maps world points with the view center subtracted in double-double, before scaling.
 */
export interface LineView {
  /** world size of one pixel (scale / height) */
  readonly pixel: number;
  /** visible rectangle in view units (a tile of a larger image is a smaller rectangle) */
  readonly left: number;
  readonly right: number;
  readonly bottom: number;
  readonly top: number;
  /** recursion stops when a piece is smaller than this many pixels (about half a pixel; 0 in exact tests) */
  readonly minSize: number;
  /** extra pixels around the rectangle so strokes that overlap the edge are kept */
  readonly margin: number;
  /** world point → view units */
  toView(x: number, y: number): [number, number];
  /** world vector (a direction times a length) → view units, without the center */
  vector(dx: number, dy: number): [number, number];
  /** world length → view units */
  length(worldLength: number): number;
  /** rotation of the view in radians (view u axis relative to world x) */
  readonly rotation: number;
  /** whether any part of the box (view units) can be visible */
  visible(minX: number, minY: number, maxX: number, maxY: number): boolean;
  /** world-space bounding box of the visible rectangle (for curves sampled in world x) */
  worldBounds(): { minX: number; minY: number; maxX: number; maxY: number };
}
