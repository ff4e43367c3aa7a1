import { referenceOrbit, type OrbitRequest, type ReferenceOrbit } from './referenceOrbit.ts';

/**
 * Reference orbits from a Web Worker (in the browser) or inline (Node, tests, CLI). One worker is kept and
 * the last orbit is cached: panning and re-coloring at the same center reuse it.
 */
type Reply = { id: number; orbit: ReferenceOrbit } | { id: number; error: string };

let worker: Worker | undefined;
let nextId = 1;
const pending = new Map<number, { resolve: (o: ReferenceOrbit) => void; reject: (e: Error) => void }>();
let cached: { key: string; orbit: Promise<ReferenceOrbit> } | undefined;

function getWorker(): Worker {
  if (worker) return worker;
  worker = new Worker(new URL('../workers/referenceOrbit.worker.ts', import.meta.url), { type: 'module' });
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

function inWorker(request: OrbitRequest, signal?: AbortSignal): Promise<ReferenceOrbit> {
  return new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    signal?.addEventListener('abort', () => {
      if (!pending.delete(id)) return;
      // the worker cannot be interrupted mid-orbit; a fresh one serves the next request
      worker?.terminate();
      worker = undefined;
      for (const entry of pending.values()) entry.reject(new DOMException('orbit cancelled', 'AbortError'));
      pending.clear();
      reject(new DOMException('orbit cancelled', 'AbortError'));
    });
    getWorker().postMessage({ id, request });
  });
}

export function computeReferenceOrbit(request: OrbitRequest, signal?: AbortSignal): Promise<ReferenceOrbit> {
  const key = JSON.stringify(request);
  if (cached?.key === key) return cached.orbit;
  const orbit =
    typeof Worker === 'undefined' ? Promise.resolve(referenceOrbit(request)) : inWorker(request, signal);
  cached = { key, orbit };
  orbit.catch(() => {
    if (cached?.key === key) cached = undefined;
  });
  return orbit;
}
