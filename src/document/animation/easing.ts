/**
 * How a segment between keyframes moves. A frame is a blend of the keyframes around it: two (linear, smooth
 * easing) or four (Catmull–Rom through the keyframes), with weights summing to 1.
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

/** Σ valueᵢ · weightᵢ: every blended quantity is one. */
export function dot(values: readonly number[], weights: readonly number[]): number {
  let sum = 0;
  for (let i = 0; i < values.length; i++) sum += values[i]! * weights[i]!;
  return sum;
}
