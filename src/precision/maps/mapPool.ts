import { RenderAborted } from '../../core/work.ts';
import type { MapReferences } from './mapBla.ts';
import { bandFrom, type MapKept, type MapKeptBuilder } from './mapKept.ts';
import type { MapReferencesRequest, MapRowsJob, MapWorkerMessage, MapWorkerReply } from './mapRows.ts';

/**
 * Map frames in module workers of their own (one per core, at most MAX_WORKERS): the first worker computes
 * the view's references, every worker takes the job, and bands of rows go to whichever is free (rows differ
 * in cost by orders of magnitude). A cancelled frame terminates the pool, which cannot interrupt a band; the
 * next frame starts a fresh one. Without Worker (Node) `mapPool` is undefined and the frame runs inline.
 */

const MAX_WORKERS = 8;
/** Rows a band holds: progress moves, and the last bands balance the cores. */
const BAND_ROWS = 4;

let pool: Worker[] | undefined;
let nextId = 1;
let tail: Promise<unknown> = Promise.resolve();

function workers(): Worker[] {
  const cores = Math.max(1, Math.min(MAX_WORKERS, navigator.hardwareConcurrency || 1));
  pool ??= Array.from(
    { length: cores },
    () => new Worker(new URL('./mapRows.worker.ts', import.meta.url), { type: 'module' }),
  );
  return pool;
}

function stop(): void {
  pool?.forEach((w) => w.terminate());
  pool = undefined;
}

export interface MapPool {
  references(request: MapReferencesRequest, signal?: AbortSignal): Promise<MapReferences>;
  /** `raise`: the kept frame this one continues, and where its own kept states go (`mapKept.ts`) */
  rows(
    job: MapRowsJob,
    signal?: AbortSignal,
    onProgress?: (done: number, total: number) => void,
    raise?: MapRaise,
  ): Promise<Float32Array>;
}

/** A map frame's part in raises of its limit: the frame it continues, and the states it keeps. */
export interface MapRaise {
  readonly from?: MapKept;
  readonly keep?: MapKeptBuilder;
}

/** Runs one request on the pool, frames one after another; rejects with RenderAborted once `signal` fires. */
function exclusive<T>(
  signal: AbortSignal | undefined,
  body: (ws: Worker[], settle: { resolve: (v: T) => void; reject: (e: unknown) => void }) => void,
): Promise<T> {
  const run = tail.then(
    () =>
      new Promise<T>((resolve, reject) => {
        if (signal?.aborted) return reject(new RenderAborted());
        const ws = workers();
        const onAbort = () => {
          stop();
          reject(new RenderAborted());
        };
        signal?.addEventListener('abort', onAbort, { once: true });
        const done = () => {
          signal?.removeEventListener('abort', onAbort);
          ws.forEach((w) => (w.onmessage = w.onerror = null));
        };
        const fail = (e: unknown) => {
          done();
          // a worker that failed may hold a half-done band: start afresh
          stop();
          reject(e);
        };
        ws.forEach((w) => (w.onerror = (event) => fail(new Error(event.message || 'map worker failed'))));
        body(ws, {
          resolve: (v) => {
            done();
            resolve(v);
          },
          reject: fail,
        });
      }),
  );
  tail = run.catch(() => undefined);
  return run;
}

export const mapPool: MapPool | undefined =
  typeof Worker === 'undefined'
    ? undefined
    : {
        references: (request, signal) =>
          exclusive<MapReferences>(signal, (ws, settle) => {
            const id = nextId++;
            ws[0]!.onmessage = (event: MessageEvent<MapWorkerReply>) => {
              const reply = event.data;
              if (reply.id !== id) return;
              if (reply.type === 'refs') settle.resolve(reply.refs);
              else if (reply.type === 'error') settle.reject(new Error(reply.error));
            };
            const message: MapWorkerMessage = { type: 'refs', id, request };
            ws[0]!.postMessage(message);
          }),
        rows: (job, signal, onProgress, raise = {}) =>
          exclusive<Float32Array>(signal, (ws, settle) => {
            const id = nextId++;
            const pixels = new Float32Array(job.width * job.height * 4);
            const total = job.width * job.height;
            let next = 0;
            let doneRows = 0;
            const give = (w: Worker) => {
              if (next >= job.height) return;
              const j0 = next;
              next = Math.min(job.height, next + BAND_ROWS);
              const message: MapWorkerMessage = {
                type: 'rows',
                id,
                j0,
                j1: next,
                ...(raise.from ? { from: bandFrom(raise.from, j0, next, job.width) } : {}),
                keep: raise.keep !== undefined,
              };
              w.postMessage(message);
            };
            for (const w of ws) {
              w.onmessage = (event: MessageEvent<MapWorkerReply>) => {
                const reply = event.data;
                if (reply.id !== id) return;
                if (reply.type === 'error') return settle.reject(new Error(reply.error));
                if (reply.type !== 'rows') return;
                pixels.set(reply.out, reply.j0 * job.width * 4);
                if (reply.kept) raise.keep?.add(reply.j0, reply.j1, reply.kept);
                doneRows += reply.j1 - reply.j0;
                onProgress?.(doneRows * job.width, total + 1);
                if (doneRows === job.height) settle.resolve(pixels);
                else give(w);
              };
              const message: MapWorkerMessage = { type: 'job', id, job };
              w.postMessage(message);
            }
            for (const w of ws) {
              give(w);
              give(w);
            }
          }),
      };
