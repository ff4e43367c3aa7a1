/**
 * Waits for a program's link in the GPU process without holding the page, where the browser offers no
 * background compile to poll (KHR_parallel_shader_compile): a worker links the same sources on a context
 * of its own and answers once its link is done. The page's first use of the program, which checks its
 * link synchronously, then waits for nothing. Without workers or OffscreenCanvas it resolves at once.
 */

export interface LinkRequest {
  readonly id: number;
  readonly vertex: string;
  readonly fragment: string;
  /** attribute locations bound before the link, as the page's program binds them */
  readonly attributes: readonly (readonly [number, string])[];
}

export interface LinkReply {
  readonly id: number;
  readonly linked: boolean;
}

let worker: Worker | undefined;
let nextId = 1;
const pending = new Map<number, () => void>();

function getWorker(): Worker {
  if (worker) return worker;
  worker = new Worker(new URL('../../workers/linkAhead.worker.ts', import.meta.url), { type: 'module' });
  worker.onmessage = (event: MessageEvent<LinkReply>) => {
    const done = pending.get(event.data.id);
    pending.delete(event.data.id);
    done?.();
  };
  worker.onerror = () => {
    // nothing to wait for: the page's own check of the link stands
    for (const done of pending.values()) done();
    pending.clear();
    worker = undefined;
  };
  return worker;
}

/** Resolves once the GPU process has linked `request`'s sources (or once that cannot be known). */
export function linkAhead(request: Omit<LinkRequest, 'id'>): Promise<void> {
  if (typeof Worker === 'undefined' || typeof OffscreenCanvas === 'undefined') return Promise.resolve();
  const id = nextId++;
  return new Promise((resolve) => {
    pending.set(id, resolve);
    getWorker().postMessage({ id, ...request } satisfies LinkRequest);
  });
}
