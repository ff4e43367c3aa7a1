import { decimalLog10 } from '../core/decimal.ts';
import type { DeepMap, DeepSupport } from '../plugins/types.ts';

/**
 * Which precision a complex-plot view gets. Light on purpose: the scene spec imports it for every view, so it
 * holds only decisions on plain numbers and strings; the arbitrary-precision code loads with the deep renderer.
 *
 * - `f32`: the fractal's own float32 program. Adequate while a pixel spans many float32 steps.
 * - `perturbation`: a reference orbit at arbitrary precision (Web Worker) plus float32 deltas with an
 *   extended exponent on the GPU; unreliable pixels are recomputed with double deltas on the CPU.
 * - `perturbation-f64`: the same orbit with double deltas, iterated on the CPU in one worker per core. The
 *   accurate mode, for pixels ≥ 2^PLAIN_F64_MIN_LOG2; and `auto`'s deep mode where the GPU is a software
 *   rasterizer, whose shader cores are the same CPU cores running a slower loop (`bench/accuracy.md`
 *   compares the modes' times). On a hardware GPU the float32 passes are far faster than any CPU.
 * - `df64`: float-float arithmetic (about 48 bits) on the GPU, no worker, for fractals whose deep-zoom
 *   support offers a df64 part; down to pixels of about 2^-42 relative to the center.
 */
export type ResolvedPrecision = 'f32' | 'perturbation' | 'perturbation-f64' | 'df64';

/** float32 carries 24 significant bits. */
const F32_EPSILON = 2 ** -23;

/**
 * Pixel spacing in float32 steps at the view's largest coordinate below which `auto` leaves float32: at 16
 * the rounding of a point is 1/16 pixel, and escape counts amplify it little for the views float32 can show;
 * below it float32 falls outside the accuracy budget that `bench/accuracy.md` checks.
 */
export const AUTO_F32_MARGIN = 16;

/**
 * How many float32 steps a pixel spans at this view, in log10 (so 1e-1000 views stay finite). Steps are
 * measured at the larger of the center and 1: every escaping orbit passes magnitudes near 1, where float32
 * resolves only 1.2e-7, even when the view sits at 0.
 */
export function float32MarginLog10(center: readonly [string, string], scale: string, height: number): number {
  const pixelLog = pixelLog2(scale, height) / Math.log2(10);
  const magLog = Math.max(decimalLog10(absText(center[0])), decimalLog10(absText(center[1])), 0);
  return pixelLog - magLog - Math.log10(F32_EPSILON);
}

/**
 * df64 carries 2 × 24 significant bits; its add and multiply round at about 2^-47 relative, and a couple of
 * bits more go in a chain of them, so a df64 step counts as 2^-46 (the float32 rule, with this epsilon).
 */
const DF64_EPSILON = 2 ** -46;

/** How many df64 steps a pixel spans at this view, in log10 (the float32 margin with df64's epsilon). */
export function df64MarginLog10(center: readonly [string, string], scale: string, height: number): number {
  return df64FromFloat32(float32MarginLog10(center, scale, height));
}

function df64FromFloat32(marginLog10: number): number {
  return marginLog10 + Math.log10(F32_EPSILON) - Math.log10(DF64_EPSILON);
}

/**
 * A df64 iteration in float32 iterations: float-float multiplies are ~20 float operations (Dekker splits,
 * no fma). Sizes df64 tiles so a draw stays inside the watchdog budget.
 */
export const DF64_ITERATION_COST = 12;

/**
 * df64's cost per pixel-iteration over perturbation's, for `auto`'s choice between them where float32 is
 * inadequate and df64 still resolves the view. Both spend their time in the per-pixel loop (perturbation's
 * reference orbit is one pixel's worth of BigInt work, and its CPU correction touches few pixels), so the
 * costs compare per pixel-iteration and the choice does not depend on the depth, only on this ratio: the
 * largest ratio measured on a software rasterizer, where df64 pays most (`bench/accuracy.md` has the
 * modes' times). At a ratio ≥ 1 `auto` would never pick df64.
 */
export const DF64_COST_PER_PERTURBATION = 0.57;

/**
 * Smallest pixel size (log2) double deltas serve without an extended exponent (`precision/kernels/doubleRows.ts`): deltas a
 * few thousand pixels wide and their squares stay far above the double range's floor (2^-1022).
 */
export const PLAIN_F64_MIN_LOG2 = -960;

/**
 * Smallest pixel size (log2) a map given as opcodes is perturbed at (`precision/maps`, double deltas with no
 * extended exponent). Their δ² terms flush to zero long before this, harmlessly: beside 2·Z·δ they are
 * negligible until Z is as small as δ, where the orbit rebases. What bounds the depth is the pixel offsets
 * themselves, which must stay normal doubles; at 2^-1010 the subnormals' spacing is 2^-64 of a pixel, below
 * the deltas' own rounding.
 */
export const MAP_MIN_PIXEL_LOG2 = -1010;

/** log2 of the pixel size, from decimal strings (finite at any depth). */
export function pixelLog2(scale: string, height: number): number {
  return (decimalLog10(scale) - Math.log10(height)) * Math.log2(10);
}

function absText(text: string): string {
  return text.trim().replace(/^[+-]/, '');
}

export interface PrecisionChoice {
  readonly precision: ResolvedPrecision;
  readonly notices: readonly string[];
  /** log10 of the float32 margin (pixel spacing in float32 steps) */
  readonly marginLog10: number;
}

/**
 * What a scene spec needs to know of the machine to choose where deep-zoom deltas run: a value a renderer
 * reports when it starts (`Renderer.device`); until one has, the GPU is taken as hardware and a view past
 * float32 is chosen again once it is known.
 */
export interface DeviceProfile {
  /** the GPU is a software rasterizer (SwiftShader, llvmpipe): its shader cores are the CPU's */
  readonly softwareGl: boolean;
  /** the GPU's name, for reports */
  readonly renderer: string;
}

/** What the choice depends on besides the view: the measured df64 cost and the device (hardware GPU by default). */
export interface ChoiceContext {
  readonly df64CostPerPerturbation?: number;
  readonly device?: Pick<DeviceProfile, 'softwareGl'>;
}

export function choosePrecision(
  requested: string,
  /** the fractal's deep-zoom support (a map's steps, where it has them), or why it has none */
  capability: (Pick<DeepSupport, 'df64'> & { readonly map?: Pick<DeepMap, 'steps'> | string }) | string,
  center: readonly [string, string],
  scale: string,
  height: number,
  {
    df64CostPerPerturbation = DF64_COST_PER_PERTURBATION,
    device = { softwareGl: false },
  }: ChoiceContext = {},
): PrecisionChoice {
  const marginLog10 = float32MarginLog10(center, scale, height);
  const f32Adequate = marginLog10 >= Math.log10(AUTO_F32_MARGIN);
  const df64Log10 = df64FromFloat32(marginLog10);
  const df64Adequate = df64Log10 >= Math.log10(AUTO_F32_MARGIN);
  const notices: string[] = [];
  const inadequate = (): string =>
    `float32 is inadequate here: a pixel spans ${formatPow10(marginLog10)} float32 steps ` +
    `(needs ≥ ${AUTO_F32_MARGIN}), so counts are wrong`;
  if (requested === 'f32') {
    if (!f32Adequate) notices.push(inadequate());
    return { precision: 'f32', notices, marginLog10 };
  }
  if (requested === 'df64') {
    if (typeof capability === 'string' || !capability.df64) {
      const unsupported = `df64 does not support this fractal${typeof capability === 'string' ? ` (${capability})` : ''}`;
      notices.push(f32Adequate ? `${unsupported}; using float32` : `${inadequate()}; ${unsupported}`);
      return { precision: 'f32', notices, marginLog10 };
    }
    if (!df64Adequate)
      notices.push(
        `df64 is inadequate here: a pixel spans ${formatPow10(df64Log10)} df64 steps ` +
          `(needs ≥ ${AUTO_F32_MARGIN}), so counts are wrong; perturbation reaches deeper`,
      );
    return { precision: 'df64', notices, marginLog10 };
  }
  const forced = requested === 'perturbation' || requested === 'perturbation-f64';
  if (forced || !f32Adequate) {
    if (typeof capability === 'string') {
      if (!f32Adequate) notices.push(`${inadequate()}; ${capability}`);
      else notices.push(`${capability}; using float32`);
      return { precision: 'f32', notices, marginLog10 };
    }
    if (typeof capability.map === 'string') {
      // a map that cannot be perturbed: df64 is auto's one way past float32, on any GPU
      if (!forced && capability.df64 && df64Adequate) return { precision: 'df64', notices, marginLog10 };
      notices.push(f32Adequate ? `${capability.map}; using float32` : `${inadequate()}; ${capability.map}`);
      return { precision: 'f32', notices, marginLog10 };
    }
    const pixel = pixelLog2(scale, height);
    if (capability.map?.steps !== undefined && pixel < MAP_MIN_PIXEL_LOG2) {
      const reach =
        `perturbation of this map reaches pixels of about ${formatPow10(MAP_MIN_PIXEL_LOG2 * Math.log10(2))}, ` +
        `and this view's are ${formatPow10(pixel * Math.log10(2))}: zoom out`;
      notices.push(f32Adequate ? `${reach}; using float32` : `${inadequate()}; ${reach}`);
      return { precision: 'f32', notices, marginLog10 };
    }
    const plainDoubles = pixel >= PLAIN_F64_MIN_LOG2;
    // auto on a software GL: double deltas on the CPU beat df64 too (`bench/accuracy.md`)
    const cpuFirst = plainDoubles && device.softwareGl;
    // auto: df64 where it resolves the view and costs less than perturbation would
    if (!forced && !cpuFirst && capability.df64 && df64Adequate && df64CostPerPerturbation < 1)
      return { precision: 'df64', notices, marginLog10 };
    if (requested === 'perturbation-f64' && !plainDoubles) {
      notices.push(
        'double deltas reach pixels of about 1e-289; this deeper view uses float32 deltas with an ' +
          'extended exponent (perturbation)',
      );
      return { precision: 'perturbation', notices, marginLog10 };
    }
    const cpu = requested === 'perturbation-f64' || (!forced && cpuFirst);
    return { precision: cpu ? 'perturbation-f64' : 'perturbation', notices, marginLog10 };
  }
  return { precision: 'f32', notices, marginLog10 };
}

function formatPow10(log10: number): string {
  return Math.abs(log10) < 4 ? (10 ** log10).toPrecision(2) : `1e${Math.round(log10)}`;
}
