import type { ShaderPart } from '../../plugins/types.ts';

/**
 * The df64 variant of a complex-plot scene: the fractal's own df64 part (`DeepSupport.df64`) and this df64
 * pixel mapping instead of the float32 fractal and `method/complexPlot`. Same channels, so colorings and the
 * raw output are the ordinary ones.
 */
export interface Df64View {
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  readonly height: number;
}

/** A double as hi = fround(x), lo = fround(x − hi): how the center and a fixed c reach the GPU. */
export function splitDouble(x: number): readonly [number, number] {
  const hi = Math.fround(x);
  return [hi, Math.fround(x - hi)];
}

/** A double's hi/lo float pair (re.hi, re.lo, im.hi, im.lo), the layout of the shaders' vec4 uniforms. */
export function complexDf64Uniform(re: number, im: number): number[] {
  return [...splitDouble(re), ...splitDouble(im)];
}

/** The df64 pixel mapping that replaces `method/complexPlot` beside a fractal's df64 part. */
export function df64MethodPart(view: Df64View): ShaderPart {
  return {
    chunks: ['method/complexPlotDf64'],
    uniforms: {
      r_centerDf: complexDf64Uniform(Number(view.center[0]), Number(view.center[1])),
      r_pixelSize: Number(view.scale) / view.height,
      r_rotation: [Math.cos(view.rotation), Math.sin(view.rotation)],
    },
  };
}
