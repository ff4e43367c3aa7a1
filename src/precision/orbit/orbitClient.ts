import { referenceOrbit, type OrbitRequest, type ReferenceOrbit } from './referenceOrbit.ts';
import { RenderAborted } from '../../core/work.ts';

/**
 * Reference orbits from a Web Worker (in the browser) or inline (Node, tests, CLI). One worker is kept and
 * the last orbit is cached: panning and re-coloring at the same center reuse it. Renders that share a
 * cached orbit cancel independently: the computation stops only when every render waiting for it has
 * cancelled.
 */
type Reply = { id: number; orbit: ReferenceOrbit } | { id: number; error: string };

let worker: Worker | undefined;
let nextId = 1;
const pending = new Map<number, { resolve: (o: ReferenceOrbit) => void; reject: (e: Error) => void }>();

interface Job {
  readonly key: string;
  readonly orbit: Promise<ReferenceOrbit>;
  /** renders still waiting for it */
  waiting: number;
  /** stops the computation (a no-op once it has finished) */
  readonly cancel: () => void;
}

let cached: Job | undefined;

const cancelled = (): RenderAborted => new RenderAborted('orbit');

function getWorker(): Worker {
  if (worker) return worker;
  worker = new Worker(new URL('../../workers/referenceOrbit.worker.ts', import.meta.url), { type: 'module' });
  worker.onmessage = (event: MessageEvent<Reply>) => {
    const reply = event.data;
    const entry = pending.get(reply.id);
    if (!entry) return;
    pending.delete(reply.id);
    if ('error' in reply) entry.reject(new Error(`reference orbit: ${reply.error}`));
    else entry.resolve(reply.orbit);
  };
  worker.onerror = (event) => {
    for (const entry of pending.values())
      entry.reject(new Error(`reference orbit worker failed: ${event.message}`));
    pending.clear();
    worker = undefined;
  };
  return worker;
}

/**
 * Starts the orbit's worker ahead of its first request (while a deep view's limit is probed), so its start
 * and script load are not on the way to the first pixels. No-op without Worker.
 */
export function startOrbitWorker(): void {
  if (typeof Worker !== 'undefined') getWorker();
}

function inWorker(request: OrbitRequest): { orbit: Promise<ReferenceOrbit>; cancel: () => void } {
  const id = nextId++;
  const orbit = new Promise<ReferenceOrbit>((resolve, reject) => {
    pending.set(id, { resolve, reject });
    getWorker().postMessage({ id, request });
  });
  const cancel = (): void => {
    const entry = pending.get(id);
    if (!entry) return;
    pending.delete(id);
    entry.reject(cancelled());
    // the worker cannot be interrupted mid-orbit; once nothing else waits on it, a fresh one serves the next
    if (pending.size === 0) {
      worker?.terminate();
      worker = undefined;
    }
  };
  return { orbit, cancel };
}

function startJob(key: string, request: OrbitRequest): Job {
  const { orbit, cancel } =
    typeof Worker === 'undefined'
      ? { orbit: Promise.resolve(referenceOrbit(request)), cancel: () => undefined }
      : inWorker(request);
  const job: Job = { key, orbit, waiting: 0, cancel };
  const start = performance.now();
  // a User Timing entry per orbit computed (not per reuse of the cached one), with its length
  orbit.then(
    (o) => performance.measure('chaos:deep-orbit', { start, detail: { length: o.main.length } }),
    () => undefined,
  );
  orbit.catch(() => {
    if (cached === job) cached = undefined;
  });
  return job;
}

export function computeReferenceOrbit(request: OrbitRequest, signal?: AbortSignal): Promise<ReferenceOrbit> {
  if (signal?.aborted) return Promise.reject(cancelled());
  const key = JSON.stringify(request);
  const job = cached?.key === key ? cached : (cached = startJob(key, request));
  job.waiting++;
  return new Promise((resolve, reject) => {
    let settled = false;
    const leave = (): boolean => {
      if (settled) return false;
      settled = true;
      job.waiting--;
      signal?.removeEventListener('abort', onAbort);
      return true;
    };
    const onAbort = (): void => {
      if (!leave()) return;
      reject(cancelled());
      if (job.waiting > 0) return;
      // uncached at once: a request for the same orbit in this same task must start afresh
      if (cached === job) cached = undefined;
      job.cancel();
    };
    signal?.addEventListener('abort', onAbort, { once: true });
    job.orbit.then(
      (orbit) => {
        if (leave()) resolve(orbit);
      },
      (error: unknown) => {
        if (leave()) reject(error instanceof Error ? error : new Error(String(error)));
      },
    );
  });
}
