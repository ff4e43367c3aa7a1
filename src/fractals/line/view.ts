import { isDecimal, parseDec } from '../../core/decimal.ts';
import type { LineView } from '../../plugins/lineSink.ts';

/** A decimal string as a double-double: hi = the nearest double, lo = the exact remainder, rounded. */
export function decimalToDoubleDouble(text: string): [number, number] {
  const hi = Number(text);
  if (!Number.isFinite(hi) || hi === 0) return [hi, 0];
  if (!isDecimal(text)) return [hi, 0];
  const { m: digits, e: k } = parseDec(text);
  const [mantissa, e2] = exactDouble(hi);
  // hi = mantissa · 2^e2 exactly; as a decimal, mantissa · 5^(−e2) · 10^e2 when e2 < 0.
  const hiDigits = e2 >= 0 ? mantissa * 2n ** BigInt(e2) : mantissa * 5n ** BigInt(-e2);
  const kh = e2 >= 0 ? 0 : e2;
  const q = Math.min(k, kh);
  const diff = digits * 10n ** BigInt(k - q) - hiDigits * 10n ** BigInt(kh - q);
  return [hi, Number(`${diff}e${q}`)];
}

/** The integer mantissa and binary exponent of a finite double: value = mantissa · 2^exponent. */
function exactDouble(value: number): [bigint, number] {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, value);
  const bits = view.getBigUint64(0);
  const negative = bits >> 63n === 1n;
  const biased = Number((bits >> 52n) & 0x7ffn);
  const fraction = bits & ((1n << 52n) - 1n);
  const mantissa = biased === 0 ? fraction : fraction | (1n << 52n);
  const exponent = (biased === 0 ? 1 : biased) - 1075;
  return [negative ? -mantissa : mantissa, exponent];
}

export interface DrawViewParams {
  readonly center: readonly [string, string];
  /** height of the view in world units, as a decimal string */
  readonly scale: string;
  readonly rotation: number;
}

/** A part of the image in canvas pixels (x from the left, y from the top). */
export interface PixelRect {
  readonly x: number;
  readonly y: number;
  readonly width: number;
  readonly height: number;
}

export interface LineViewOptions {
  /** draw only this part of the image (PNG tiles); default the whole image */
  readonly tile?: PixelRect;
  /** recursion cut-off in pixels; default 0.5 */
  readonly minSize?: number;
  /** kept border around the visible part, in pixels; default 2 */
  readonly margin?: number;
}

/** The view of a `draw` render at an image size, following the pixel contract of `shared/reference`. */
export function createLineView(
  params: DrawViewParams,
  width: number,
  height: number,
  opts: LineViewOptions = {},
): LineView {
  const [cxHi, cxLo] = decimalToDoubleDouble(params.center[0]);
  const [cyHi, cyLo] = decimalToDoubleDouble(params.center[1]);
  const pixel = Number(params.scale) / height;
  const cos = Math.cos(params.rotation);
  const sin = Math.sin(params.rotation);
  const tile = opts.tile ?? { x: 0, y: 0, width, height };
  const margin = opts.margin ?? 2;
  const left = tile.x - width / 2;
  const right = left + tile.width;
  const top = height / 2 - tile.y;
  const bottom = top - tile.height;
  const inv = 1 / pixel;
  const toWorld = (u: number, v: number): [number, number] => [
    cxHi + (u * cos - v * sin) * pixel,
    cyHi + (u * sin + v * cos) * pixel,
  ];
  return {
    pixel,
    left,
    right,
    bottom,
    top,
    minSize: opts.minSize ?? 0.5,
    margin,
    rotation: params.rotation,
    toView(x, y) {
      // Subtract the center first (in two parts) so the offset keeps every bit before it is scaled.
      const dx = x - cxHi - cxLo;
      const dy = y - cyHi - cyLo;
      return [(dx * cos + dy * sin) * inv, (dy * cos - dx * sin) * inv];
    },
    vector: (dx, dy) => [(dx * cos + dy * sin) * inv, (dy * cos - dx * sin) * inv],
    length: (worldLength) => worldLength * inv,
    visible: (minX, minY, maxX, maxY) =>
      maxX >= left - margin && minX <= right + margin && maxY >= bottom - margin && minY <= top + margin,
    worldBounds() {
      const corners = [
        toWorld(left, bottom),
        toWorld(right, bottom),
        toWorld(left, top),
        toWorld(right, top),
      ];
      const xs = corners.map((c) => c[0]);
      const ys = corners.map((c) => c[1]);
      return { minX: Math.min(...xs), minY: Math.min(...ys), maxX: Math.max(...xs), maxY: Math.max(...ys) };
    },
  };
}
