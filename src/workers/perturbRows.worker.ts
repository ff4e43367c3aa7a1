/// <reference lib="webworker" />
import { perturbRange, type RowsJob } from '../precision/perturbRows.ts';

/**
 * Double-delta perturbation of image pixels off the main thread, one worker per core (`perturbPool.ts`). A
 * render sends its job (orbits and BLA tables) once, then ranges of pixels; each comes back transferred.
 */
export type RowsMessage =
  | { readonly type: 'job'; readonly id: number; readonly job: RowsJob }
  | { readonly type: 'range'; readonly id: number; readonly start: number; readonly end: number };

const scope = self as unknown as DedicatedWorkerGlobalScope;
let current: { id: number; job: RowsJob } | undefined;

scope.onmessage = (event: MessageEvent<RowsMessage>) => {
  const message = event.data;
  if (message.type === 'job') {
    current = { id: message.id, job: message.job };
    return;
  }
  const { id, start, end } = message;
  try {
    if (current?.id !== id) throw new Error(`pixels for job ${id} arrived before the job`);
    const out = new Float32Array((end - start) * 4);
    const result = perturbRange(current.job, start, end, out);
    scope.postMessage({ id, start, end, out, ...result }, [out.buffer]);
  } catch (error) {
    scope.postMessage({ id, start, error: error instanceof Error ? error.message : String(error) });
  }
};
