import { color } from '../../schema/fields.ts';
import { paletteStops, samplePalette, type PaletteName } from '../palettes.ts';

/** Shared pieces of the line colorings: colors travel as packed 0xRRGGBB so strokes can be batched by color. */
export const background = color.default('#0e1117');

export function packHex(hex: string): number {
  return parseInt(hex.slice(1), 16);
}

export function packRgb([r, g, b]: readonly [number, number, number]): number {
  const byte = (c: number) => Math.max(0, Math.min(255, Math.round(c * 255)));
  return (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

/** A palette sampled into `steps` packed colors per cycle: a lookup per primitive instead of a blend. */
export function paletteTable(name: PaletteName, steps = 256): (t: number) => number {
  const stops = paletteStops(name);
  const table = Array.from({ length: steps }, (_, i) => packRgb(samplePalette(stops, i / steps)));
  return (t) => {
    const x = t - Math.floor(t);
    return table[Math.min(steps - 1, Math.floor(x * steps))]!;
  };
}
