import { hexToRgb } from '../core/color.ts';
import { oneOf } from '../schema/fields.ts';

/** Named cyclic gradients (sRGB stops); the palette chunk blends between neighbours and wraps. */
export const PALETTES = {
  classic: ['#000764', '#206bcb', '#edffff', '#ffaa00', '#000200'],
  fire: ['#000000', '#7a0a00', '#ff5a00', '#ffd75e', '#ffffff', '#ff9a1f'],
  ocean: ['#001322', '#03506f', '#2ec4b6', '#cbf3f0', '#0b7a75'],
  electric: ['#120136', '#035aa6', '#40bad5', '#fcbf1e', '#f5f5f5', '#8b1e3f'],
  grayscale: ['#000000', '#ffffff'],
} as const satisfies Record<string, readonly string[]>;

export type PaletteName = keyof typeof PALETTES;
export const paletteName = oneOf(Object.keys(PALETTES) as [PaletteName, ...PaletteName[]]);

export function paletteStops(name: PaletteName): [number, number, number][] {
  return PALETTES[name].map(hexToRgb);
}

export function paletteUniforms(name: PaletteName): { c_palette: number[][]; c_paletteSize: number } {
  const stops = paletteStops(name);
  const padded = [...stops];
  while (padded.length < 8) padded.push([0, 0, 0]);
  return { c_palette: padded, c_paletteSize: stops.length };
}

/** CPU reference of `palette(t)`. */
export function samplePalette(
  stops: readonly (readonly [number, number, number])[],
  t: number,
): [number, number, number] {
  // A NaN or infinite t (bad channels) falls back to the first stop instead of indexing out of range.
  const f0 = Number.isFinite(t) ? t - Math.floor(t) : 0;
  const x = f0 * stops.length;
  const i = Math.min(Math.floor(x), stops.length - 1);
  const j = i + 1 === stops.length ? 0 : i + 1;
  const f = x - i;
  const a = stops[i]!;
  const b = stops[j]!;
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}
