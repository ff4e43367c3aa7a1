/// <reference lib="webworker" />
import { probeLimit } from '../scene/limitChoice.ts';
import type { LimitMessage } from '../scene/resolveLimit.ts';

/**
 * Chooses an iteration limit off the main thread: the perturbation probe iterates its grid for up to seconds
 * at a parabolic point, a high limit's census for a second, either of which would freeze the page.
 */
const scope = self as unknown as DedicatedWorkerGlobalScope;

scope.onmessage = async (event: MessageEvent<LimitMessage>) => {
  const { id, keyframe, size } = event.data;
  try {
    scope.postMessage({ id, choice: await probeLimit(keyframe, size) });
  } catch (error) {
    scope.postMessage({ id, error: error instanceof Error ? error.message : String(error) });
  }
};
