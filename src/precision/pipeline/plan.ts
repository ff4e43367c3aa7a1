import type { DeepMap, DeepPlane, ShaderPart } from '../../plugins/types.ts';
import { pixelLog2, PLAIN_F64_MIN_LOG2 } from '../choose.ts';
import {
  BACKWARD_LIMIT,
  BLA_MAX_LEVELS,
  BLA_MIN_LEVEL,
  BLA_ROUNDINGS,
  REBASE_ROUNDINGS,
  STEP_ROUNDINGS,
} from './limits.ts';

/**
 * The perturbation variant of a complex-plot scene: what the deep renderer needs (strings and numbers only,
 * so building it loads no arbitrary-precision code) and the shader parts of its two passes.
 */
export interface DeepPlan {
  readonly plane: DeepPlane;
  readonly power: number;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  /** the fixed c of the dynamical plane */
  readonly c?: readonly [number, number];
  readonly maxiter: number;
  readonly bailout: number;
  /**
   * GPU: plain float32 deltas while the pixels stay inside float32's range, else extended exponents.
   * `double`: double deltas on the CPU (`precision/kernels/doubleRows.ts`), the GPU only colors.
   */
  readonly deltas: 'plain' | 'extended' | 'double';
  /**
   * Where the GPU pass's flagged pixels are recomputed: `pool`, double deltas in the workers, for pixels
   * double deltas serve (≥ 2^PLAIN_F64_MIN_LOG2); `mirror`, the per-pixel extended-exponent mirror, deeper.
   */
  readonly correction: 'pool' | 'mirror';
  /** the map as opcodes, where it is not z^power + c (`precision/maps`, double deltas) */
  readonly steps?: DeepMap['steps'];
}

/**
 * Smallest pixel size (log2) that plain float32 deltas serve: 14 bits above float32's smallest normal
 * (2^-126), room for deltas a few hundred pixels wide to shrink a little (2Zδ with small Z) before they flush.
 */
const PLAIN_DELTA_MIN_LOG2 = -112;

/** Texels per row of the reference orbit texture: a power of two (the shader masks and shifts). */
export const ORBIT_TEXTURE_SHIFT = 12;
export const ORBIT_TEXTURE_WIDTH = 1 << ORBIT_TEXTURE_SHIFT;

/** The view fields a plan is made from (the plan's own, with the document's names). */
export interface DeepViewParams extends Pick<DeepPlan, 'center' | 'scale' | 'rotation'> {
  /** image height in pixels (the pixel size decides the delta type) */
  readonly height: number;
}

/** `mode`: `perturbation` iterates deltas on the GPU, `perturbation-f64` double deltas on the CPU. */
export function deepPlan(
  map: DeepMap,
  p: DeepViewParams,
  mode: 'perturbation' | 'perturbation-f64' = 'perturbation',
): DeepPlan {
  const pixel = pixelLog2(p.scale, p.height);
  return {
    plane: map.plane,
    power: map.power,
    center: p.center,
    scale: p.scale,
    rotation: p.rotation,
    ...(map.plane === 'dynamical' && map.c ? { c: map.c } : {}),
    maxiter: map.iterations,
    bailout: map.bailout,
    deltas: mode === 'perturbation-f64' ? 'double' : pixel >= PLAIN_DELTA_MIN_LOG2 ? 'plain' : 'extended',
    correction: pixel >= PLAIN_F64_MIN_LOG2 ? 'pool' : 'mirror',
    ...(map.steps ? { steps: map.steps } : {}),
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
        D_DYNAMICAL: plan.plane === 'dynamical',
        D_ORBIT_WIDTH: ORBIT_TEXTURE_WIDTH,
        D_ORBIT_SHIFT: ORBIT_TEXTURE_SHIFT,
        D_BLA_MAX_LEVELS: BLA_MAX_LEVELS,
        D_BLA_MIN_LEVEL: BLA_MIN_LEVEL,
        D_BACKWARD_LIMIT: BACKWARD_LIMIT,
        D_STEP_ROUNDINGS: STEP_ROUNDINGS,
        D_BLA_ROUNDINGS: BLA_ROUNDINGS,
        D_REBASE_ROUNDINGS: REBASE_ROUNDINGS,
        D_KEEP: false,
      },
      slots: {
        ...orbitSlots,
        delta: [plan.deltas === 'extended' ? 'deep/deltaFe' : 'deep/deltaPlain'],
        output: ['deep/outputRaw'],
      },
      uniforms: {
        f_iterations: plan.maxiter,
        f_bailout2: plan.bailout * plan.bailout,
        f_logBailout: Math.log(plan.bailout),
        r_rotation: [Math.cos(plan.rotation), Math.sin(plan.rotation)],
      },
    },
  ];
}

/**
 * The perturbation pass of `parts` (`deepRawPart`'s) keeping each pixel's checkpoint, which a raise of the
 * frame's limit continues from (`KeptDeltas`).
 */
export function keptRawParts(parts: readonly ShaderPart[]): ShaderPart[] {
  return parts.map((part) =>
    part.defines && 'D_KEEP' in part.defines ? { ...part, defines: { ...part.defines, D_KEEP: true } } : part,
  );
}

/** The progress probe between passes: running pixels per 8×8 block of the tile. */
export function deepProbeParts(): ShaderPart[] {
  return [{ chunks: ['deep/probe'], uniforms: {} }];
}

/** The coloring pass over corrected channels. */
export function deepColorParts(coloring: ShaderPart): ShaderPart[] {
  return [
    { chunks: ['complex/math'], uniforms: {} },
    coloring,
    { chunks: ['deep/colorize'], slots: { output: ['output/color'] }, uniforms: {} },
  ];
}
