import type { Keyframe } from '../document/schema.ts';
import type { ViewSize } from '../plugins/types.ts';
import type { IterationChoice } from './iterationLimit.ts';
import { chooseIterations, limitView, probesDeep } from './limitProbe.ts';

/**
 * A keyframe's limit at an output size, probed where this runs (the limit worker, or inline in Node): the
 * perturbation probe (`scene/deepLimit.ts`) is loaded only for a view that needs it, so a shallow view
 * loads no deep-zoom code.
 */
export async function probeLimit(keyframe: Keyframe, size: ViewSize): Promise<IterationChoice | undefined> {
  const view = limitView(keyframe, size);
  if (!view) return undefined;
  if (!probesDeep(view)) return chooseIterations(view);
  const { deepChoice } = await import('./deepLimit.ts');
  return deepChoice(keyframe, size);
}
