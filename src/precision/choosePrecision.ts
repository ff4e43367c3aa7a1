/**
 * Which precision a complex-plot view gets. Light on purpose: the scene spec imports it for every view, so it
 * holds only decisions on plain numbers and strings; the arbitrary-precision code loads with the deep renderer.
 *
 * - `f32`: the fractal's own float32 program. Adequate while a pixel spans many float32 steps.
 * - `perturbation`: a reference orbit at arbitrary precision (Web Worker) plus float32 deltas with an
 *   extended exponent on the GPU; unreliable pixels are recomputed with double deltas on the CPU.
 */
export type ResolvedPrecision = 'f32' | 'perturbation';

/** float32 carries 24 significant bits. */
const F32_EPSILON = 2 ** -23;

/**
 * Pixel spacing in float32 steps at the view's largest coordinate below which `auto` leaves float32: at 16
 * the rounding of a point is 1/16 pixel, and escape counts amplify it little for the views float32 can show.
 * Measured (1920×1080 around −0.745 + 0.1i, 5000 iterations, float32 mirror against doubles): margin 2 gives
 * 73–82 % exact counts, margin 16 gives 73–93 %; below 16 float32 is outside the 95 % budget, so it stays.
 */
export const AUTO_F32_MARGIN = 16;

/** log10 of a positive decimal string without parsing it to a double (which underflows below 1e-308). */
export function decimalLog10(text: string): number {
  const match = /^[+-]?(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/.exec(text.trim());
  if (!match) return NaN;
  const int = (match[1] ?? '').replace(/^0+/, '');
  const frac = match[2] ?? '';
  const exp = Number(match[3] ?? 0);
  const digits = (int + frac).replace(/^0+/, '');
  if (digits.length === 0) return -Infinity;
  // position of the leading digit relative to the decimal point
  const lead = int.length > 0 ? int.length - 1 : -(frac.length - digits.length) - 1;
  return exp + lead + Math.log10(Number(`${digits[0]}.${digits.slice(1, 17)}0`));
}

/**
 * How many float32 steps a pixel spans at this view, in log10 (so 1e-1000 views stay finite). Steps are
 * measured at the larger of the center and 1: every escaping orbit passes magnitudes near 1, where float32
 * resolves only 1.2e-7, even when the view sits at 0.
 */
export function float32MarginLog10(center: readonly [string, string], scale: string, height: number): number {
  const pixelLog = decimalLog10(scale) - Math.log10(height);
  const magLog = Math.max(decimalLog10(absText(center[0])), decimalLog10(absText(center[1])), 0);
  return pixelLog - magLog - Math.log10(F32_EPSILON);
}

function absText(text: string): string {
  return text.trim().replace(/^[+-]/, '');
}

export interface DeepCapability {
  readonly fractal: 'mandelbrot' | 'julia';
  readonly power: number;
}

/** Whether perturbation can render this fractal (integer powers of z^p + c); else why not. */
export function deepCapability(type: string, power: number): DeepCapability | string {
  if (type !== 'mandelbrot' && type !== 'julia') return `perturbation does not support the ${type} fractal`;
  if (!Number.isInteger(power) || power < 2) return `perturbation needs an integer power ≥ 2 (got ${power})`;
  return { fractal: type, power };
}

export interface PrecisionChoice {
  readonly precision: ResolvedPrecision;
  readonly notices: readonly string[];
  /** log10 of the float32 margin (pixel spacing in float32 steps) */
  readonly marginLog10: number;
}

export function choosePrecision(
  requested: string,
  capability: DeepCapability | string,
  center: readonly [string, string],
  scale: string,
  height: number,
): PrecisionChoice {
  const marginLog10 = float32MarginLog10(center, scale, height);
  const f32Adequate = marginLog10 >= Math.log10(AUTO_F32_MARGIN);
  const notices: string[] = [];
  const inadequate = (): string =>
    `float32 is inadequate here: a pixel spans ${formatPow10(marginLog10)} float32 steps ` +
    `(needs ≥ ${AUTO_F32_MARGIN}), so counts are wrong`;
  if (requested === 'f32') {
    if (!f32Adequate) notices.push(inadequate());
    return { precision: 'f32', notices, marginLog10 };
  }
  if (requested === 'perturbation' || !f32Adequate) {
    if (typeof capability === 'string') {
      if (!f32Adequate) notices.push(`${inadequate()}; ${capability}`);
      else notices.push(`${capability}; using float32`);
      return { precision: 'f32', notices, marginLog10 };
    }
    return { precision: 'perturbation', notices, marginLog10 };
  }
  return { precision: 'f32', notices, marginLog10 };
}

function formatPow10(log10: number): string {
  return Math.abs(log10) < 4 ? (10 ** log10).toPrecision(2) : `1e${Math.round(log10)}`;
}
