import { hexToRgb } from '../core/color.ts';
import { z } from '../schema/zod.ts';
import { color, flag, num } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { fract, hsvToRgb } from './color.ts';

export const rootSchema = z.strictObject({
  type: z.literal('root'),
  hueOffset: num(0, 1).default(0),
  saturation: num(0, 1).default(0.75),
  /** brightness falls as exp(−shading · count) */
  shading: num(0, 10).default(0.05),
  /** shade by the continuous count nu when the fractal provides one (nu ≥ 0) */
  smooth: flag.default(true),
  noRoot: color.default('#000000'),
});

/** 1 − 1/φ: hues k·(1 − 1/φ) stay well apart for any number of roots. */
export const GOLDEN_HUE_STEP = 0.3819660113;

export const root: ColoringPlugin<typeof rootSchema> = {
  id: 'root',
  label: 'Root',
  description:
    'Newton basins: a hue per root, darker the longer convergence took; "no root" has its own color.',
  schema: rootSchema,
  interpolation: {
    hueOffset: 'linear',
    saturation: 'linear',
    shading: 'linear',
    smooth: 'step',
    noRoot: 'color',
  },
  appliesTo: ['escape'],
  needs: [],
  shader: (p) => ({
    chunks: ['coloring/root'],
    uniforms: {
      c_hueOffset: p.hueOffset,
      c_saturation: p.saturation,
      c_shading: p.shading,
      c_smooth: p.smooth ? 1 : 0,
      c_noRoot: hexToRgb(p.noRoot),
    },
  }),
  reference: (p) => {
    const noRoot = hexToRgb(p.noRoot);
    return (ch) => {
      if (!(ch.cls >= 0)) return noRoot;
      const s = p.smooth && ch.nu >= 0 ? ch.nu : ch.count >= 0 ? ch.count : 0;
      const v = Math.exp(-p.shading * Math.min(s, 1e4));
      return hsvToRgb(fract(p.hueOffset + Math.floor(ch.cls + 0.5) * GOLDEN_HUE_STEP), p.saturation, v);
    };
  },
};
