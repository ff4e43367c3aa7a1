import type { ShaderPart } from '../plugins/types.ts';
import type { DeepCapability } from './choosePrecision.ts';

/**
 * The df64 variant of a complex-plot scene: the fractal's df64 chunk and the df64 pixel mapping instead of
 * the float32 fractal and `method/complexPlot`. Same channels, so colorings and the raw output are the
 * ordinary ones.
 */
export interface Df64View {
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  readonly height: number;
  /** Julia parameter */
  readonly c?: readonly [number, number];
  readonly iterations: number;
  readonly bailout: number;
  readonly interiorCheck: boolean;
  readonly periodicity: boolean;
}

/** A double as hi = fround(x), lo = fround(x − hi): how the center and Julia c reach the GPU. */
export function splitDouble(x: number): readonly [number, number] {
  const hi = Math.fround(x);
  return [hi, Math.fround(x - hi)];
}

/** A double's hi/lo float pair (re.hi, re.lo, im.hi, im.lo), the layout of the shaders' vec4 uniforms. */
function complexUniform(re: number, im: number): number[] {
  return [...splitDouble(re), ...splitDouble(im)];
}

/** The fractal's df64 part and the df64 pixel mapping; `slots` are the coloring's orbit slots. */
export function df64Parts(
  cap: DeepCapability,
  view: Df64View,
  slots: Readonly<Record<string, readonly string[]>>,
  trap: boolean,
): { readonly fractal: ShaderPart; readonly method: ShaderPart } {
  const julia = cap.fractal === 'julia';
  return {
    fractal: {
      chunks: [julia ? 'fractal/julia_df64' : 'fractal/mandelbrot_df64'],
      defines: {
        F_POWER: cap.power,
        F_PERIODICITY: view.periodicity,
        ...(julia ? {} : { F_INTERIOR_CHECK: view.interiorCheck && cap.power === 2 && !trap }),
      },
      slots,
      uniforms: {
        d_one: 1,
        f_iterations: view.iterations,
        f_bailout2: view.bailout * view.bailout,
        f_logBailout: Math.log(view.bailout),
        ...(julia ? { f_cDf: complexUniform(view.c?.[0] ?? 0, view.c?.[1] ?? 0) } : {}),
      },
    },
    method: {
      chunks: ['method/complexPlotDf64'],
      uniforms: {
        r_centerDf: complexUniform(Number(view.center[0]), Number(view.center[1])),
        r_pixelSize: Number(view.scale) / view.height,
        r_rotation: [Math.cos(view.rotation), Math.sin(view.rotation)],
      },
    },
  };
}
