/// <reference lib="webworker" />
import {
  applyJobUpdate,
  type RowsJob,
  type RowsMessage,
  type RowsReply,
} from '../precision/kernels/rowsJob.ts';
import { CHECKPOINT, perturbRange } from '../precision/kernels/doubleRows.ts';

/**
 * Double-delta perturbation of image pixels off the main thread, one worker per core (`precision/pipeline/rowPool.ts`). A
 * render sends its job once — the orbits and BLA tables only where they differ from the worker's last job —
 * then ranges of pixels; each comes back transferred.
 */
const scope = self as unknown as DedicatedWorkerGlobalScope;
let current: { id: number; job: RowsJob } | { id: number; error: string } | undefined;

scope.onmessage = (event: MessageEvent<RowsMessage>) => {
  const message = event.data;
  if (message.type === 'job') {
    try {
      current = {
        id: message.id,
        job: applyJobUpdate(message, current && 'job' in current ? current.job : undefined),
      };
    } catch (error) {
      // said in reply to the job's first range: a job message has no reply of its own
      current = { id: message.id, error: error instanceof Error ? error.message : String(error) };
    }
    return;
  }
  const { id, start, end } = message;
  try {
    if (current?.id !== id) throw new Error(`pixels for job ${id} arrived before the job`);
    if ('error' in current) throw new Error(current.error);
    const out = new Float32Array((end - start) * 4);
    const reach = current.job.reach ? new Float32Array(end - start) : undefined;
    const checkpoints =
      current.job.horizon === undefined ? undefined : new Float64Array((end - start) * CHECKPOINT);
    const result = perturbRange(current.job, start, end, out, reach, checkpoints, message.resume);
    const reply: RowsReply = {
      id,
      start,
      end,
      out,
      ...(reach ? { reach } : {}),
      ...(checkpoints ? { checkpoints } : {}),
      ...result,
    };
    const transfer = [
      out.buffer,
      ...(reach ? [reach.buffer] : []),
      ...(checkpoints ? [checkpoints.buffer] : []),
    ];
    scope.postMessage(reply, transfer);
  } catch (error) {
    const reply: RowsReply = { id, start, error: error instanceof Error ? error.message : String(error) };
    scope.postMessage(reply);
  }
};
