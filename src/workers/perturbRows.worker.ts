/// <reference lib="webworker" />
import { perturbRange, type RowsJob, type RowsResult } from '../precision/perturbRows.ts';

/**
 * Double-delta perturbation of image pixels off the main thread, one worker per core (`perturbPool.ts`). A
 * render sends its job (orbits and BLA tables) once, then ranges of pixels; each comes back transferred.
 */
export type RowsMessage =
  | { readonly type: 'job'; readonly id: number; readonly job: RowsJob }
  | { readonly type: 'range'; readonly id: number; readonly start: number; readonly end: number };

export type RowsReply =
  | ({
      readonly id: number;
      readonly start: number;
      readonly end: number;
      readonly out: Float32Array;
    } & RowsResult)
  | { readonly id: number; readonly start: number; readonly error: string };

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
    const reply: RowsReply = { id, start, end, out, ...result };
    scope.postMessage(reply, [out.buffer]);
  } catch (error) {
    const reply: RowsReply = { id, start, error: error instanceof Error ? error.message : String(error) };
    scope.postMessage(reply);
  }
};
