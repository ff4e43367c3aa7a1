import { RenderAborted } from '../core/work.ts';
import type { Keyframe } from '../document/schema.ts';
import type { ViewSize } from '../plugins/types.ts';
import type { IterationChoice } from './iterationLimit.ts';
import { probeLimit } from './limitChoice.ts';
import { limitKey, limitView, probesApart, probesDeep, startLimit } from './limitProbe.ts';

/**
 * The iteration limit of a view whose probe would hold the main thread, chosen before its scene
 * (`keyframeScene` is synchronous and never perturbs): a deep view's perturbation probe, or a shallow
 * probe of much work (a high fixed limit's census, a deeper view's raises). It runs in a module worker in
 * the browser, so the page answers input meanwhile, and inline in Node (tests, tools); the perturbation
 * code loads, in either, only for a view that needs it. One worker is kept; a cancelled probe ends it (a
 * probe cannot be interrupted), and the next starts a fresh one. Choices are cached, as the probe's own
 * cache does in the worker.
 */
type Reply = { id: number; choice: IterationChoice | undefined } | { id: number; error: string };

export interface LimitMessage {
  readonly id: number;
  readonly keyframe: Keyframe;
  readonly size: ViewSize;
}

const CACHE_SIZE = 16;
const cache = new Map<string, IterationChoice | undefined>();

let worker: Worker | undefined;
let nextId = 1;
const pending = new Map<
  number,
  { resolve: (choice: IterationChoice | undefined) => void; reject: (e: Error) => void }
>();

function getWorker(): Worker {
  if (worker) return worker;
  worker = new Worker(new URL('../workers/limitProbe.worker.ts', import.meta.url), { type: 'module' });
  worker.onmessage = (event: MessageEvent<Reply>) => {
    const reply = event.data;
    const entry = pending.get(reply.id);
    if (!entry) return;
    pending.delete(reply.id);
    if ('error' in reply) entry.reject(new Error(`iteration limit: ${reply.error}`));
    else entry.resolve(reply.choice);
  };
  worker.onerror = (event) => {
    for (const entry of pending.values())
      entry.reject(new Error(`iteration limit worker failed: ${event.message}`));
    pending.clear();
    worker = undefined;
  };
  return worker;
}

function inWorker(
  keyframe: Keyframe,
  size: ViewSize,
  signal?: AbortSignal,
): Promise<IterationChoice | undefined> {
  const id = nextId++;
  return new Promise((resolve, reject) => {
    const onAbort = (): void => {
      if (!pending.delete(id)) return;
      reject(new RenderAborted('iteration limit'));
      if (pending.size === 0) {
        worker?.terminate();
        worker = undefined;
      }
    };
    const settle =
      <T>(done: (value: T) => void) =>
      (value: T): void => {
        signal?.removeEventListener('abort', onAbort);
        done(value);
      };
    pending.set(id, { resolve: settle(resolve), reject: settle(reject) });
    signal?.addEventListener('abort', onAbort, { once: true });
    getWorker().postMessage({ id, keyframe, size } satisfies LimitMessage);
  });
}

/**
 * The limit of a keyframe's view at an output size when its probe runs apart (`probesApart`); undefined
 * when `keyframeScene` chooses it itself (a light probe, or a view with no limit to choose). Rejects with
 * `RenderAborted` once `signal` fires.
 */
export async function resolveLimit(
  keyframe: Keyframe,
  size: ViewSize,
  signal?: AbortSignal,
): Promise<IterationChoice | undefined> {
  if (signal?.aborted) throw new RenderAborted('iteration limit');
  const view = limitView(keyframe, size);
  if (!view || !probesApart(view)) return undefined;
  const key = limitKey(view);
  if (cache.has(key)) return cache.get(key);
  let choice: IterationChoice | undefined;
  if (typeof Worker === 'undefined') {
    choice = await probeLimit(keyframe, size);
    if (signal?.aborted) throw new RenderAborted('iteration limit');
  } else choice = await inWorker(keyframe, size, signal);
  cache.set(key, choice);
  if (cache.size > CACHE_SIZE) cache.delete(cache.keys().next().value!);
  return choice;
}

/**
 * The limit a deep view's frame may start at before its probe answers, or undefined where it waits for the
 * probe (a view that does not take the perturbation probe, or whose choice is cached and so at hand): the
 * fixed limit, whose census the frame's own pixels give, or the depth's limit auto's probe starts from,
 * which the frame meets the probe's choice from (`provisionalRaise`). Perturbation probes cost up to seconds;
 * the frame's first coarse image need not wait for them.
 */
export function provisionalLimit(keyframe: Keyframe, size: ViewSize): IterationChoice | undefined {
  const view = limitView(keyframe, size);
  if (!view || !probesDeep(view) || cache.has(limitKey(view))) return undefined;
  return {
    mode: view.fractal.iterations(view.params) === 'auto' ? 'auto' : 'fixed',
    iterations: startLimit(view),
    census: { points: 0, proven: 0, atLimit: 0 },
    capped: false,
    provisional: true,
  };
}
