/// <reference lib="webworker" />
import {
  mapRows,
  referencesOf,
  type MapRowsJob,
  type MapWorkerMessage,
  type MapWorkerReply,
} from './mapRows.ts';
import { MAP_STATE } from './mapPerturbation.ts';

/**
 * A map frame off the main thread (`mapPool.ts`): a view's references (fixed-point orbits and their tables)
 * on request, then a job and bands of its rows, each band transferred back.
 */
const scope = self as unknown as DedicatedWorkerGlobalScope;
let current: { id: number; job: MapRowsJob } | undefined;

scope.onmessage = (event: MessageEvent<MapWorkerMessage>) => {
  const message = event.data;
  const reply = (r: MapWorkerReply, transfer: Transferable[] = []) => scope.postMessage(r, transfer);
  try {
    if (message.type === 'refs') {
      reply({ type: 'refs', id: message.id, refs: referencesOf(message.request) });
    } else if (message.type === 'job') {
      current = { id: message.id, job: message.job };
    } else {
      if (current?.id !== message.id) throw new Error(`rows for job ${message.id} arrived before the job`);
      const pixels = (message.j1 - message.j0) * current.job.width;
      const out = new Float32Array(pixels * 4);
      const kept = message.keep ? new Float64Array(pixels * MAP_STATE) : undefined;
      mapRows(current.job, message.j0, message.j1, out, {
        ...(message.from ? { from: message.from } : {}),
        ...(kept ? { kept } : {}),
      });
      const { id, j0, j1 } = message;
      reply(
        { type: 'rows', id, j0, j1, out, ...(kept ? { kept } : {}) },
        kept ? [out.buffer, kept.buffer] : [out.buffer],
      );
    }
  } catch (error) {
    reply({ type: 'error', id: message.id, error: error instanceof Error ? error.message : String(error) });
  }
};
