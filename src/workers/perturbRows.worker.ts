/// <reference lib="webworker" />
import { perturbRows, type RowsJob } from '../precision/perturbRows.ts';

/**
 * Double-delta perturbation of image rows off the main thread, one worker per core (`perturbPool.ts`). A
 * render sends its job (orbits and BLA tables) once, then batches of rows; each batch comes back transferred.
 */
export type RowsMessage =
  | { readonly type: 'job'; readonly id: number; readonly job: RowsJob }
  | { readonly type: 'rows'; readonly id: number; readonly rowStart: number; readonly rowEnd: number };

const scope = self as unknown as DedicatedWorkerGlobalScope;
let current: { id: number; job: RowsJob } | undefined;

scope.onmessage = (event: MessageEvent<RowsMessage>) => {
  const message = event.data;
  if (message.type === 'job') {
    current = { id: message.id, job: message.job };
    return;
  }
  const { id, rowStart, rowEnd } = message;
  try {
    if (current?.id !== id) throw new Error(`rows for job ${id} arrived before the job`);
    const out = new Float32Array((rowEnd - rowStart) * current.job.width * 4);
    const result = perturbRows(current.job, rowStart, rowEnd, out);
    scope.postMessage({ id, rowStart, rowEnd, out, ...result }, [out.buffer]);
  } catch (error) {
    scope.postMessage({ id, rowStart, error: error instanceof Error ? error.message : String(error) });
  }
};
