/**
 * Constants the CPU perturbation (`precision/kernels/pixelMirror.ts`, `precision/bla/linearBla.ts`) and the GPU program (`precision/pipeline/plan.ts` defines) must
 * share. Light on purpose: the scene spec of every view imports it, so it holds numbers only.
 */

/** Backward error (pixels) above which a count counts as unreliable and is recomputed with double deltas. */
export const BACKWARD_LIMIT = 2 ** -6;

/** Shortest stored BLA step is 2^BLA_MIN_LEVEL iterations: a skip of one or two costs what the steps do. */
export const BLA_MIN_LEVEL = 2;

/** Most BLA levels a table may have on the GPU: steps up to 2^(BLA_MIN_LEVEL + 23) iterations. */
export const BLA_MAX_LEVELS = 24;

/**
 * Root-mean-square rounding of a plain perturbation step, in units of u times the sum of its terms'
 * magnitudes; every backward-error tally (GPU pass, mirror, double-delta rows) weighs its steps with these.
 */
export const STEP_ROUNDINGS = 2;

/**
 * The same for a BLA step: A and B rounded to the delta type, two products, a sum. The terms its radius lets
 * it drop come on top, √l for a skip of l iterations.
 */
export const BLA_ROUNDINGS = 3;

/** The same for a rebase: the sum Z + δ, and Z itself stored rounded. */
export const REBASE_ROUNDINGS = 1;
