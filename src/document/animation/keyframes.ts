import { decimalLog10, formatLog10 } from '../../core/decimal.ts';
import { HEX_COLOR, hexToRgb, oklabToSrgb, rgbToHex, srgbToOklab, type Rgb } from '../../core/color.ts';
import { colorings, fractals, renderMethods } from '../../registry/registry.ts';
import type { Interpolation, InterpolationKind } from '../../plugins/types.ts';
import type { Keyframe } from '../schema.ts';
import { blendAt, dot, type Blend } from './easing.ts';
import { blendDecimals, followZoom, zoomFrame, type ZoomFrame } from './zoomPath.ts';

/**
 * Between-keyframe values: the frame's blend of keyframes (`easing.ts`), each parameter combined by its
 * plugin's interpolation kind; a center that zooms follows the zoom (`zoomPath.ts`).
 */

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
  const zoom = scaleField ? segmentZoom(points, scaleField, base, next) : undefined;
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
    if (!values.every((v) => typeof v === 'string' && HEX_COLOR.test(v))) return base;
    const labs = values.map((v) => srgbToOklab(hexToRgb(v as string)));
    return rgbToHex(
      oklabToSrgb(
        [0, 1, 2].map((c) =>
          dot(
            labs.map((l) => l[c]!),
            weights,
          ),
        ) as Rgb,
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

/** The segment's zoom frame when its scale field holds decimal strings at every blended point. */
function segmentZoom(
  points: readonly { params: Part; weight: number }[],
  field: string,
  base: Part,
  next: Part,
): ZoomFrame | undefined {
  const a = base[field];
  const b = next[field];
  const scales = points.map((p) => p.params[field]);
  if (typeof a !== 'string' || typeof b !== 'string' || !scales.every((v) => typeof v === 'string'))
    return undefined;
  return zoomFrame(
    scales as string[],
    points.map((p) => p.weight),
    a,
    b,
  );
}
