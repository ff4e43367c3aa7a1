import { z } from '../schema/zod.ts';
import { color, flag, int, oneOf } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { hexToRgb, type Rgb } from '../core/color.ts';
import { pcg, pixelHash } from './hash.ts';

export const randomSchema = z.strictObject({
  type: z.literal('random'),
  seed: int(0, 2147483647).default(1),
  /** per pixel: television static (the paper); per count: one random color per iteration band */
  by: oneOf(['pixel', 'count']).default('pixel'),
  grayscale: flag.default(false),
  interior: color.default('#000000'),
});

/** Color of a 32-bit hash: bytes 2, 1, 0 as red, green, blue (or byte 0 as gray), as in `random.glsl`. */
export function hashColor(h: number, grayscale: boolean): Rgb {
  if (grayscale) {
    const g = (h & 255) / 255;
    return [g, g, g];
  }
  return [((h >>> 16) & 255) / 255, ((h >>> 8) & 255) / 255, (h & 255) / 255];
}

export const random: ColoringPlugin<typeof randomSchema> = {
  id: 'random',
  label: 'Random',
  description:
    'A random color per escaped pixel (or per iteration count) from an integer hash; bounded pixels take the interior color.',
  schema: randomSchema,
  interpolation: { seed: 'step', by: 'step', grayscale: 'step', interior: 'color' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p) => ({
    chunks: ['coloring/random'],
    uniforms: {
      c_seed: p.seed,
      c_byCount: p.by === 'count' ? 1 : 0,
      c_grayscale: p.grayscale ? 1 : 0,
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p) => {
    const interior = hexToRgb(p.interior);
    const seedHash = pcg(p.seed);
    return (ch, i, j) => {
      if (!(ch.count >= 0)) return interior;
      // uint(count) on the GPU truncates; counts above 2^32 cannot occur (iterations ≤ 10^7).
      const h = p.by === 'count' ? pcg((Math.trunc(ch.count) + seedHash) >>> 0) : pixelHash(i, j, p.seed);
      return hashColor(h, p.grayscale);
    };
  },
};
