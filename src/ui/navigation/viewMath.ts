import {
  addDec,
  decFromNumber,
  formatDec,
  magnitude,
  mulDec,
  parseDec,
  roundDec,
  roundSignificant,
} from '../../core/decimal.ts';

/** The 2D view of a complex plot or a drawing: decimal-string center and height, rotation in radians. */
export interface PlaneView {
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
}

/** The 2D view of render parameters that have one (center, scale, rotation). */
export function planeViewOf(render: Readonly<Record<string, unknown>>): PlaneView | undefined {
  if (!Array.isArray(render.center) || typeof render.scale !== 'string') return undefined;
  return {
    center: render.center as [string, string],
    scale: render.scale as string,
    rotation: typeof render.rotation === 'number' ? render.rotation : 0,
  };
}

export interface ScreenPoint {
  readonly x: number;
  readonly y: number;
}

export interface ViewportSize {
  readonly width: number;
  readonly height: number;
}

/**
 * A similarity of the screen: the content under `from` moves to `to`, magnified by `zoom` (2 = twice as
 * close) and turned by `turn` radians (counter-clockwise as seen on screen) about that point.
 */
export interface Gesture {
  readonly from: ScreenPoint;
  readonly to: ScreenPoint;
  readonly zoom?: number;
  readonly turn?: number;
}

/** Screen position (CSS pixels from the top left) to view offsets in units of the view height, y up. */
function uv(p: ScreenPoint, size: ViewportSize): [number, number] {
  return [(p.x - size.width / 2) / size.height, (size.height / 2 - p.y) / size.height];
}

function rotate([x, y]: [number, number], r: number): [number, number] {
  const c = Math.cos(r);
  const s = Math.sin(r);
  return [x * c - y * s, x * s + y * c];
}

/** Screen displacement (y down) to the view's y-up frame, so angles measured there are counter-clockwise. */
export function screenAngle(a: ScreenPoint, b: ScreenPoint): number {
  return Math.atan2(a.y - b.y, b.x - a.x);
}

/** Wraps to (−π, π] so a long spin keeps the number small. */
export function wrapAngle(r: number): number {
  const wrapped = r - 2 * Math.PI * Math.round(r / (2 * Math.PI));
  return wrapped === -Math.PI ? Math.PI : wrapped;
}

/**
 * The point of the plane under a screen point, in doubles (for tests and for reading a position). This is
 * the pixel contract with continuous coordinates: pixel (i, j)'s center is the screen point (i + ½, j + ½).
 */
export function screenToPlane(view: PlaneView, size: ViewportSize, p: ScreenPoint): [number, number] {
  const [ox, oy] = rotate(uv(p, size), view.rotation);
  const scale = Number(view.scale);
  return [Number(view.center[0]) + ox * scale, Number(view.center[1]) + oy * scale];
}

/**
 * Applies a gesture so the plane point under `from` ends up under `to`, for any rotation and aspect ratio
 * (the paper's bug 7.5 came from rotating before correcting for aspect). The offset is computed in units of
 * the view height as a double and added to the decimal center exactly, so deep views stay exact.
 */
export function applyGesture(view: PlaneView, size: ViewportSize, gesture: Gesture): PlaneView {
  const zoom = gesture.zoom ?? 1;
  const turn = gesture.turn ?? 0;
  if (!(zoom > 0) || !Number.isFinite(zoom) || !Number.isFinite(turn)) return view;
  // Turning the camera clockwise turns the content counter-clockwise on screen.
  const rotation = wrapAngle(view.rotation - turn);
  const before = rotate(uv(gesture.from, size), view.rotation);
  const after = rotate(uv(gesture.to, size), rotation);
  const offset: [number, number] = [before[0] - after[0] / zoom, before[1] - after[1] / zoom];
  const scale = parseDec(view.scale);
  const nextScale = zoom === 1 ? scale : roundSignificant(mulDec(scale, decFromNumber(1 / zoom)), 17);
  // Center digits finer than 1e-6 of a pixel carry no information; dropping them keeps strings short.
  const quantum = magnitude(nextScale) - Math.ceil(Math.log10(Math.max(1, size.height))) - 6;
  const move = (c: string, o: number) =>
    formatDec(roundDec(addDec(parseDec(c), mulDec(scale, decFromNumber(o))), quantum));
  return {
    center: [move(view.center[0], offset[0]), move(view.center[1], offset[1])],
    scale: formatDec(nextScale),
    rotation,
  };
}
