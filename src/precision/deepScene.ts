import type { ShaderPart } from '../plugins/types.ts';
import type { DeepCapability } from './choosePrecision.ts';

/**
 * The perturbation variant of a complex-plot scene: what the deep renderer needs (strings and numbers only,
 * so building it loads no arbitrary-precision code) and the shader parts of its two passes.
 */
export interface DeepPlan {
  readonly fractal: 'mandelbrot' | 'julia';
  readonly power: number;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  /** Julia parameter */
  readonly c?: readonly [number, number];
  readonly maxiter: number;
  readonly bailout: number;
}

/** Texels per row of the reference orbit texture. */
export const ORBIT_TEXTURE_WIDTH = 4096;
/** Bits a float32 rebase may cancel before a pixel is recomputed (see `precision/perturb.ts`). */
export const DEEP_LOSS_BITS = 12;

export interface DeepParams {
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  readonly c?: readonly [number, number];
  readonly iterations: number;
  readonly bailout: number;
}

export function deepPlan(cap: DeepCapability, p: DeepParams): DeepPlan {
  return {
    fractal: cap.fractal,
    power: cap.power,
    center: p.center,
    scale: p.scale,
    rotation: p.rotation,
    ...(cap.fractal === 'julia' && p.c ? { c: p.c } : {}),
    maxiter: p.iterations,
    bailout: p.bailout,
  };
}

/** The perturbation pass: fractal deltas, the deep pixel mapping and the flagged raw output. */
export function deepRawPart(
  plan: DeepPlan,
  orbitSlots: Readonly<Record<string, readonly string[]>>,
): ShaderPart[] {
  return [
    {
      chunks: ['deep/perturbation', 'deep/complexPlotDeep'],
      defines: {
        F_POWER: plan.power,
        D_JULIA: plan.fractal === 'julia',
        D_ORBIT_WIDTH: ORBIT_TEXTURE_WIDTH,
        D_LOSS_BITS: DEEP_LOSS_BITS,
      },
      slots: { ...orbitSlots, output: ['deep/output_raw'] },
      uniforms: {
        f_iterations: plan.maxiter,
        f_bailout2: plan.bailout * plan.bailout,
        f_logBailout: Math.log(plan.bailout),
        r_rotation: [Math.cos(plan.rotation), Math.sin(plan.rotation)],
      },
    },
  ];
}

/** The coloring pass over corrected channels. */
export function deepColorParts(coloring: ShaderPart): ShaderPart[] {
  return [
    { chunks: ['complex/math'], uniforms: {} },
    coloring,
    { chunks: ['deep/colorize'], slots: { output: ['output/color'] }, uniforms: {} },
  ];
}
