import type { ShaderPart } from '../plugins/types.ts';
import { assemble } from '../shaders/assemble.ts';
import { chunkLibraries } from '../shaders/library.ts';
import { MAX_SLICED_PIXELS } from '../scene/limitRaise.ts';
import type { OutputMode, SceneSpec } from '../scene/sceneSpec.ts';

/**
 * How a float32 escape-time frame is cut into slices of iterations, whichever backend keeps its pixels'
 * state between the slices (`webgl2/slices.ts` in float targets, `webgpu/keptFrame.ts` in a storage
 * buffer): pure, so both backends and their tests share one plan.
 */

/** Slice ends are multiples of this: the unrolled loop checks periodicity between 32-iteration chunks. */
export const SLICE_ALIGN = 32;
/** A sliced tile is never smaller than this: below it, a draw's fixed cost dominates. */
const MIN_SLICED_TILE_PIXELS = 128 * 128;
/** Fewest iterations of a slice the budget chooses: fewer, and each draw's wait for its fence dominates. */
const MIN_AUTO_SLICE = 256;
/** The uniform holding the limit: everything else of the escape program fixes the state. */
export const ITERATIONS_UNIFORM = 'f_iterations';
const ORBIT_SLOTS = ['orbit_init', 'orbit_step'];
/** The float32 escape loop, whose bounds slots (`escape_enter`, `escape_leave`) a sliced program fills. */
export const SLICED_LOOP = 'fractal/escapeLoop';

/**
 * The parts of a scene whose escape loop can be cut, or undefined: no float32 escape loop (deep, df64, root
 * finding), or a coloring that follows the orbit (its state is not kept).
 */
export function sliceableParts(spec: SceneSpec, output: OutputMode): readonly ShaderPart[] | undefined {
  if (spec.deep || !spec.program) return undefined;
  const parts = spec.program[output];
  if (parts.some((p) => ORBIT_SLOTS.some((slot) => (p.slots?.[slot]?.length ?? 0) > 0))) return undefined;
  if (!parts.some((p) => ITERATIONS_UNIFORM in p.uniforms)) return undefined;
  return parts;
}

/**
 * Iterations per draw for a scene, or undefined when its tiles run whole: `forced` (a test, a caller that
 * means to raise the limit later) or what keeps a tile of a useful size inside `budget`.
 */
export function sliceLength(spec: SceneSpec, budget: number, forced?: number): number | undefined {
  if (spec.width * spec.height > MAX_SLICED_PIXELS) return undefined;
  const wanted =
    forced ??
    (spec.iterations * MIN_SLICED_TILE_PIXELS > budget
      ? Math.max(MIN_AUTO_SLICE, budget / MIN_SLICED_TILE_PIXELS)
      : undefined);
  if (wanted === undefined) return undefined;
  const length = Math.max(SLICE_ALIGN, Math.floor(wanted / SLICE_ALIGN) * SLICE_ALIGN);
  return length < spec.iterations ? length : undefined;
}

/**
 * Iterations per draw for a frame that keeps its state whatever its cost (one whose limit may be raised):
 * its `sliceLength`, else the whole limit in one slice, so it takes no more draws than the frame drawn whole.
 */
export function keptSliceLength(spec: SceneSpec, budget: number, forced?: number): number | undefined {
  if (spec.width * spec.height > MAX_SLICED_PIXELS) return undefined;
  return sliceLength(spec, budget, forced) ?? stateLimit(spec);
}

/** Where a frame's state stands once iterated: its limit rounded up to a slice end. */
export function stateLimit(spec: Pick<SceneSpec, 'iterations'>): number {
  return Math.max(SLICE_ALIGN, Math.ceil(spec.iterations / SLICE_ALIGN) * SLICE_ALIGN);
}

/**
 * What a frame's state depends on: the escape program, its uniforms but the limit, the size. Two specs of
 * one key continue each other's state.
 */
export function stateKey(spec: SceneSpec): string {
  const parts = spec.program!.raw;
  const uniforms = parts.flatMap((p) =>
    Object.entries(p.uniforms).filter(([name]) => name !== ITERATIONS_UNIFORM),
  );
  const source = assemble(chunkLibraries.glsl, { language: 'glsl', parts }).source;
  return JSON.stringify([spec.width, spec.height, source, uniforms]);
}
