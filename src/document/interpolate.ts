import { colorings, fractals, renderMethods } from '../plugins/registry.ts';
import type { Interpolation, InterpolationKind } from '../plugins/types.ts';
import type { Keyframe } from './schema.ts';

/**
 * Between-keyframe values. A frame is a blend of the keyframes around it: two (linear, smooth easing) or
 * four (Catmull–Rom through the keyframes), with weights summing to 1. Each parameter combines the blended
 * keyframes by its plugin's interpolation kind; a center that zooms follows the zoom, in exact decimals.
 */

export const EASINGS = ['linear', 'smooth', 'catmullRom'] as const;
export type Easing = (typeof EASINGS)[number];

/** Keyframe indexes and their weights for one moment; `from`/`to` bound the segment, `u` is its local time. */
export interface Blend {
  readonly points: readonly { readonly index: number; readonly weight: number }[];
  readonly from: number;
  readonly to: number;
  readonly u: number;
}

export function blendAt(count: number, position: number, easing: Easing): Blend {
  const last = count - 1;
  const p = Math.min(Math.max(position, 0), last);
  const from = Math.min(Math.floor(p), Math.max(last - 1, 0));
  const to = Math.min(from + 1, last);
  const u = p - from;
  if (easing === 'catmullRom') {
    const u2 = u * u;
    const u3 = u2 * u;
    return {
      from,
      to,
      u,
      points: [
        { index: Math.max(from - 1, 0), weight: (-u3 + 2 * u2 - u) / 2 },
        { index: from, weight: (3 * u3 - 5 * u2 + 2) / 2 },
        { index: to, weight: (-3 * u3 + 4 * u2 + u) / 2 },
        { index: Math.min(to + 1, last), weight: (u3 - u2) / 2 },
      ],
    };
  }
  const w = easing === 'smooth' ? u * u * (3 - 2 * u) : u;
  return {
    from,
    to,
    u,
    points: [
      { index: from, weight: 1 - w },
      { index: to, weight: w },
    ],
  };
}

/** The keyframe at a fractional position 0 … count − 1; the segment's easing is its first keyframe's. */
export function interpolateKeyframes(keyframes: readonly Keyframe[], position: number): Keyframe {
  if (keyframes.length === 0) throw new Error('keyframes: expected at least one keyframe');
  const p = Math.min(Math.max(position, 0), keyframes.length - 1);
  if (Number.isInteger(p)) return keyframes[p]!;
  const from = Math.floor(p);
  const blend = blendAt(keyframes.length, p, keyframes[from]!.easing ?? 'linear');
  const out = {
    fractal: interpolatePart(keyframes, blend, 'fractal', 'type', (id) => fractals.get(id)?.interpolation),
    render: interpolatePart(
      keyframes,
      blend,
      'render',
      'method',
      (id) => renderMethods.get(id)?.interpolation,
    ),
    shader: interpolatePart(keyframes, blend, 'shader', 'type', (id) => colorings.get(id)?.interpolation),
  };
  const easing = keyframes[from]!.easing;
  return (easing ? { ...out, easing } : out) as Keyframe;
}

type Part = Readonly<Record<string, unknown>>;

function interpolatePart<K extends 'fractal' | 'render' | 'shader'>(
  keyframes: readonly Keyframe[],
  blend: Blend,
  part: K,
  key: string,
  interpolationOf: (id: string) => Interpolation<Record<string, unknown>> | undefined,
): Keyframe[K] {
  const base = keyframes[blend.from]![part] as Part;
  const next = keyframes[blend.to]![part] as Part;
  // A different plugin on the next keyframe cannot blend: hold this one until the cut.
  if (base[key] !== next[key]) return base as Keyframe[K];
  const interpolation = interpolationOf(String(base[key])) ?? {};
  // Neighbours of another plugin stand in as the segment's own ends (a clamped spline).
  const points = blend.points.map(({ index, weight }) => {
    const candidate = keyframes[index]![part] as Part;
    const same = candidate[key] === base[key];
    return { params: same ? candidate : index < blend.from ? base : next, weight };
  });
  const scaleField = Object.keys(interpolation).find((f) => interpolation[f] === 'logDecimal');
  const zoom = scaleField ? zoomFrame(points, scaleField, base, next) : undefined;
  const out: Record<string, unknown> = {};
  for (const [field, value] of Object.entries(base)) {
    const kind = interpolation[field];
    const values = points.map((p) => p.params[field]);
    const weights = points.map((p) => p.weight);
    out[field] =
      !kind || values.every((v) => sameValue(v, value))
        ? value
        : combine(kind, values, weights, [base[field], next[field]], zoom);
  }
  return out as Keyframe[K];
}

/** `values` and `weights` follow the blend's points; `ends` are the segment's own two values. */
function combine(
  kind: InterpolationKind,
  values: readonly unknown[],
  weights: readonly number[],
  ends: readonly [unknown, unknown],
  zoom: ZoomFrame | undefined,
): unknown {
  // The segment's first keyframe: first of two points, second of Catmull–Rom's four.
  const baseIndex = values.length === 2 ? 0 : 1;
  const base = values[baseIndex];
  if (kind === 'step') return base;
  if (kind === 'decimal') {
    return mapLeaves([...ends, ...values], (leaves) => {
      const [a, b, ...all] = leaves as string[];
      return zoom ? followZoom(a!, b!, zoom) : blendDecimals(all, weights, baseIndex);
    });
  }
  return mapLeaves(values, (leaves) => combineScalar(kind, leaves, weights, baseIndex));
}

/** Applies `fn` to the values at each position of equally shaped arrays (a center's re and im, say). */
function mapLeaves(values: readonly unknown[], fn: (leaves: readonly unknown[]) => unknown): unknown {
  const first = values[0];
  if (Array.isArray(first)) {
    if (!values.every((v) => Array.isArray(v) && v.length === first.length)) return first;
    return first.map((_, i) =>
      mapLeaves(
        values.map((v) => (v as unknown[])[i]),
        fn,
      ),
    );
  }
  return fn(values);
}

function combineScalar(
  kind: InterpolationKind,
  values: readonly unknown[],
  weights: readonly number[],
  baseIndex: number,
): unknown {
  const base = values[baseIndex];
  if (kind === 'color') {
    if (!values.every((v) => typeof v === 'string' && HEX.test(v))) return base;
    const labs = values.map((v) => srgbToOklab(hexToRgb(v as string)));
    return rgbToHex(
      oklabToSrgb(
        [0, 1, 2].map((c) =>
          dot(
            labs.map((l) => l[c]!),
            weights,
          ),
        ) as Vec3,
      ),
    );
  }
  if (kind === 'logDecimal') {
    if (!values.every((v) => typeof v === 'string')) return base;
    return formatLog10(
      dot(
        values.map((v) => decimalLog10(v as string)),
        weights,
      ),
    );
  }
  if (!values.every((v) => typeof v === 'number' && Number.isFinite(v))) return base;
  const numbers = values as readonly number[];
  if (kind === 'log' && numbers.every((v) => v > 0)) return Math.exp(dot(numbers.map(Math.log), weights));
  if (kind === 'angle') return dot(unwrapAngles(numbers, baseIndex), weights);
  if (kind === 'log' || kind === 'linear') return dot(numbers, weights);
  return base;
}

function dot(values: readonly number[], weights: readonly number[]): number {
  let sum = 0;
  for (let i = 0; i < values.length; i++) sum += values[i]! * weights[i]!;
  return sum;
}

function sameValue(a: unknown, b: unknown): boolean {
  if (Array.isArray(a) && Array.isArray(b))
    return a.length === b.length && a.every((v, i) => sameValue(v, b[i]));
  return a === b;
}

/** Each angle moved by whole turns so that it is within half a turn of the one before it (shortest arc). */
export function unwrapAngles(angles: readonly number[], baseIndex: number): number[] {
  const out = [...angles];
  const turn = 2 * Math.PI;
  const near = (value: number, ref: number) => value - turn * Math.round((value - ref) / turn);
  for (let i = baseIndex + 1; i < out.length; i++) out[i] = near(out[i]!, out[i - 1]!);
  for (let i = baseIndex - 1; i >= 0; i--) out[i] = near(out[i]!, out[i + 1]!);
  return out;
}

// ---- zoom frame -------------------------------------------------------------------------------------------

/**
 * How far along a zooming segment the view is, measured by scale: with s(t) the interpolated scale, the
 * center moves by (s0 − s(t)) / (s0 − s1) of the way. Then the target keeps its place on screen while the
 * view shrinks around it, whatever the depth. Both weights are kept so the center can be formed from the
 * nearer end: near the target its offset (and its rounding error) shrinks with the view.
 */
interface ZoomFrame {
  /** fraction of the way from the first end */
  readonly along: number;
  /** 1 − along, computed without cancellation */
  readonly remaining: number;
  /** log10 of the interpolated scale, to size the digits kept */
  readonly log10Scale: number;
}

function zoomFrame(
  points: readonly { params: Part; weight: number }[],
  field: string,
  base: Part,
  next: Part,
): ZoomFrame | undefined {
  const a = base[field];
  const b = next[field];
  if (
    typeof a !== 'string' ||
    typeof b !== 'string' ||
    !points.every((p) => typeof p.params[field] === 'string')
  )
    return undefined;
  const ln10 = Math.LN10;
  const l0 = decimalLog10(a) * ln10;
  const total = decimalLog10(b) * ln10 - l0;
  if (Math.abs(total) < 1e-12) return undefined;
  const log10Scale = dot(
    points.map((p) => decimalLog10(p.params[field] as string)),
    points.map((p) => p.weight),
  );
  const moved = log10Scale * ln10 - l0;
  return {
    along: Math.expm1(moved) / Math.expm1(total),
    remaining: (-Math.exp(total) * Math.expm1(moved - total)) / Math.expm1(total),
    log10Scale,
  };
}

function followZoom(a: string, b: string, zoom: ZoomFrame): string {
  const from = parseDecimal(a);
  const to = parseDecimal(b);
  const digits = Math.min(from.e, to.e, Math.floor(zoom.log10Scale) - KEPT_DIGITS);
  const value =
    zoom.along <= 0.5
      ? add(from, mulNumber(sub(to, from), zoom.along))
      : add(to, mulNumber(sub(from, to), zoom.remaining));
  return formatDecimal(round(value, digits));
}

function blendDecimals(values: readonly string[], weights: readonly number[], baseIndex: number): string {
  const decimals = values.map(parseDecimal);
  const base = decimals[baseIndex]!;
  let sum = base;
  for (let i = 0; i < decimals.length; i++) {
    if (i !== baseIndex && weights[i] !== 0) sum = add(sum, mulNumber(sub(decimals[i]!, base), weights[i]!));
  }
  const finest = Math.min(...decimals.map((d) => d.e));
  return formatDecimal(round(sum, finest - KEPT_DIGITS));
}

// ---- exact decimals ---------------------------------------------------------------------------------------

/** digits kept below the view's height (or below the inputs' last digit): far beyond any pixel */
const KEPT_DIGITS = 20;

/** m · 10^e, exact. */
interface Decimal {
  readonly m: bigint;
  readonly e: number;
}

export function parseDecimal(text: string): Decimal {
  const match = /^([+-]?)(\d*)\.?(\d*)(?:[eE]([+-]?\d+))?$/.exec(text.trim());
  if (!match || (match[2] === '' && match[3] === ''))
    throw new Error(`expected a decimal number, got "${text}"`);
  const [, sign, int, frac, exp] = match;
  const m = BigInt((int || '0') + frac);
  return { m: sign === '-' ? -m : m, e: Number(exp ?? 0) - frac!.length };
}

export function formatDecimal(d: Decimal): string {
  let { m, e } = d;
  if (m === 0n) return '0';
  while (m % 10n === 0n) {
    m /= 10n;
    e++;
  }
  const negative = m < 0n;
  let digits = (negative ? -m : m).toString();
  if (e >= 0) digits += '0'.repeat(e);
  else if (-e >= digits.length) digits = '0.' + '0'.repeat(-e - digits.length) + digits;
  else digits = digits.slice(0, digits.length + e) + '.' + digits.slice(digits.length + e);
  return (negative ? '-' : '') + digits;
}

function align(a: Decimal, b: Decimal): [bigint, bigint, number] {
  const e = Math.min(a.e, b.e);
  return [a.m * 10n ** BigInt(a.e - e), b.m * 10n ** BigInt(b.e - e), e];
}

function add(a: Decimal, b: Decimal): Decimal {
  const [x, y, e] = align(a, b);
  return { m: x + y, e };
}

function sub(a: Decimal, b: Decimal): Decimal {
  const [x, y, e] = align(a, b);
  return { m: x - y, e };
}

/** Times a double, taken at its 17 significant digits (the double's own precision). */
function mulNumber(a: Decimal, w: number): Decimal {
  if (w === 0 || a.m === 0n) return { m: 0n, e: 0 };
  const d = parseDecimal(w.toPrecision(17));
  return { m: a.m * d.m, e: a.e + d.e };
}

/** Rounds half away from zero to a multiple of 10^e. */
function round(a: Decimal, e: number): Decimal {
  if (a.e >= e) return a;
  const scale = 10n ** BigInt(e - a.e);
  const negative = a.m < 0n;
  const abs = negative ? -a.m : a.m;
  const q = (abs + scale / 2n) / scale;
  return { m: negative ? -q : q, e };
}

/** log10 of a positive decimal string, valid beyond the double range (1e-400, say). */
export function decimalLog10(text: string): number {
  const d = parseDecimal(text);
  const digits = (d.m < 0n ? -d.m : d.m).toString();
  if (digits === '0') return -Infinity;
  const lead = digits.slice(0, 17);
  return Math.log10(Number(`0.${lead}`)) + digits.length + d.e;
}

/** 10^x as a decimal string in scientific form with 17 significant digits. */
export function formatLog10(x: number): string {
  let exponent = Math.floor(x);
  let mantissa = 10 ** (x - exponent);
  if (mantissa >= 10) {
    mantissa /= 10;
    exponent++;
  }
  const m = formatDecimal(parseDecimal(mantissa.toPrecision(17)));
  return exponent === 0 ? m : `${m}e${exponent}`;
}

// ---- OKLab -----------------------------------------------------------------------------------------------

type Vec3 = [number, number, number];
const HEX = /^#[0-9a-fA-F]{6}$/;

function hexToRgb(hex: string): Vec3 {
  const v = parseInt(hex.slice(1), 16);
  return [((v >> 16) & 255) / 255, ((v >> 8) & 255) / 255, (v & 255) / 255];
}

function rgbToHex(rgb: Vec3): string {
  return (
    '#' +
    rgb
      .map((c) =>
        Math.round(Math.min(Math.max(c, 0), 1) * 255)
          .toString(16)
          .padStart(2, '0'),
      )
      .join('')
  );
}

const toLinear = (c: number) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
const toGamma = (c: number) => (c <= 0.0031308 ? 12.92 * c : 1.055 * Math.max(c, 0) ** (1 / 2.4) - 0.055);

/** Björn Ottosson's OKLab, from gamma-encoded sRGB. */
export function srgbToOklab(rgb: Vec3): Vec3 {
  const [r, g, b] = rgb.map(toLinear) as Vec3;
  const l = Math.cbrt(0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b);
  const m = Math.cbrt(0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b);
  const s = Math.cbrt(0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b);
  return [
    0.2104542553 * l + 0.793617785 * m - 0.0040720468 * s,
    1.9779984951 * l - 2.428592205 * m + 0.4505937099 * s,
    0.0259040371 * l + 0.7827717662 * m - 0.808675766 * s,
  ];
}

export function oklabToSrgb(lab: Vec3): Vec3 {
  const [L, a, b] = lab;
  const l = (L + 0.3963377774 * a + 0.2158037573 * b) ** 3;
  const m = (L - 0.1055613458 * a - 0.0638541728 * b) ** 3;
  const s = (L - 0.0894841775 * a - 1.291485548 * b) ** 3;
  return [
    4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
    -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
    -0.0041960863 * l - 0.7034186147 * m + 1.707614701 * s,
  ].map(toGamma) as Vec3;
}
