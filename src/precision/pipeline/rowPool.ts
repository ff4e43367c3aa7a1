import {
  ORBIT_PARTS,
  type JobUpdate,
  type OrbitPart,
  type RowsJob,
  type RowsMessage,
  type RowsReply,
  type RowsResult,
} from '../kernels/rowsJob.ts';
import { CHECKPOINT, perturbRange } from '../kernels/doubleRows.ts';
import { RenderAborted, SLICE_MS, yieldToBrowser } from '../../core/work.ts';

/**
 * Runs `perturbRange` over a job's pixels (the whole image, or the listed ones) in a pool of workers, one per
 * core, handing out batches as workers come free (rows differ in cost by orders of magnitude, so a fixed
 * split would leave a core idle).
 * Without Worker (Node: tests, the bench) the batches run inline, yielding between them. A cancelled render
 * terminates the pool: a batch cannot be interrupted, and a fresh pool serves the next render. Renders run
 * one after another.
 */
export interface RowsRender extends RowsResult {
  /** [count, class, nu, trap] per pixel: rows from the top, or the job's listed pixels in their order */
  readonly pixels: Float32Array;
  /** per pixel, in the order of `pixels`, where the job asks (`RowsJob.reach`) */
  readonly reach?: Float32Array;
  /** per pixel, `CHECKPOINT` numbers each, where the job asks (`RowsJob.horizon`) */
  readonly checkpoints?: Float64Array;
  readonly workers: number;
}

export interface RowsOptions {
  readonly signal?: AbortSignal;
  readonly onProgress?: (done: number, total: number) => void;
}

/** Pixels a batch holds: small enough that progress moves and the last batches balance the cores. */
const BATCH_PIXELS = 4096;

/** Most workers: beyond this the job copies cost more than the cores give. */
const MAX_WORKERS = 8;

/**
 * Bytes of job copies (one per worker: orbits and BLA tables, tens of bytes per iteration) the pool may hold
 * at once; a phone with many cores gets fewer workers for a long orbit rather than a copy for each.
 */
const JOB_COPIES_BUDGET = 256 * 2 ** 20;

function jobBytes(job: RowsJob): number {
  const orbit = (o: RowsJob['main']) => o.x.byteLength + o.y.byteLength;
  const bla = (t: RowsJob['blaMain']) =>
    t ? t.ax.byteLength * 6 + t.count.byteLength * 2 + t.weight.byteLength : 0;
  // a quadratic table: 12 doubles an entry, 4 more for its bound
  const quad = (t: RowsJob['quadMain']) => (t ? t.ax.byteLength * 16 : 0);
  const rebase = job.rebase === job.main ? 0 : orbit(job.rebase);
  const blaRebase = job.blaRebase === job.blaMain ? 0 : bla(job.blaRebase);
  const quadRebase = job.quadRebase === job.quadMain ? 0 : quad(job.quadRebase);
  return orbit(job.main) + rebase + bla(job.blaMain) + blaRebase + quad(job.quadMain) + quadRebase;
}

let pool: Worker[] | undefined;
let nextId = 1;
let tail: Promise<unknown> = Promise.resolve();

const cancelled = (): RenderAborted => new RenderAborted();

function poolSize(): number {
  const cores = typeof navigator === 'undefined' ? 1 : navigator.hardwareConcurrency || 1;
  return Math.max(1, Math.min(MAX_WORKERS, cores));
}

/**
 * Starts the pool's workers ahead of their first job (a frame calls this as its reference orbit starts), so
 * their start and script load overlap the orbit instead of delaying the first pixels. No-op without Worker.
 */
export function startPool(): void {
  if (typeof Worker !== 'undefined') getPool();
}

function getPool(): Worker[] {
  pool ??= Array.from(
    { length: poolSize() },
    () => new Worker(new URL('../../workers/perturbRows.worker.ts', import.meta.url), { type: 'module' }),
  );
  return pool;
}

/**
 * Per worker, the orbit parts its last job had, held weakly: the parts of a view left behind may be
 * collected here while the worker still holds its copies.
 */
const held = new WeakMap<Worker, Map<OrbitPart, WeakRef<object> | null | undefined>>();

function weakly<T extends object>(value: T | null | undefined): WeakRef<T> | null | undefined {
  return value ? new WeakRef(value) : value;
}

/**
 * The job as `worker` is to be sent it, leaving out the orbit parts it already holds. What it holds is noted
 * once the job is posted (`noteHeld`): a copy abandoned half way (its render over) leaves the worker with
 * its last job's parts, which the next render's update must not take for sent.
 */
function jobUpdate(worker: Worker, job: RowsJob): JobUpdate {
  const before = held.get(worker);
  const kept = ORBIT_PARTS.filter((part) => {
    const had = before?.get(part);
    return before?.has(part) && (had instanceof WeakRef ? had.deref() : had) === job[part];
  });
  // the checkpoints to resume from go with their ranges (`feed`)
  const sent = Object.fromEntries(
    Object.entries(job).filter(([key]) => key !== 'resume' && !(kept as readonly string[]).includes(key)),
  );
  return { job: sent as JobUpdate['job'], kept };
}

/** Notes the orbit parts of `job`, just posted to `worker`, as those it holds. */
function noteHeld(worker: Worker, job: RowsJob): void {
  held.set(worker, new Map(ORBIT_PARTS.map((part) => [part, weakly(job[part])])));
}

/**
 * Arrays at least this large are copied and transferred, not cloned with the job: the structured clone of a
 * long orbit's tables (tens of arrays of up to megabytes each, in one message) would be one long task on the
 * page, while copies can be spread over tasks and a transfer costs nothing per byte.
 */
const TRANSFER_BYTES = 2 ** 16;

/** Elements of an array copied between two looks at the clock. */
const COPY_CHUNK = 2 ** 16;

/**
 * The update with its large arrays copied, a few milliseconds of copies per task, and listed for transfer.
 * A part the job holds twice (the rebase orbit that is the main one) is copied once. Undefined when `live()`
 * turns false meanwhile.
 */
async function transferable(
  update: JobUpdate,
  live: () => boolean,
): Promise<{ update: JobUpdate; transfer: ArrayBuffer[] } | undefined> {
  const transfer: ArrayBuffer[] = [];
  const copies = new Map<object, object>();
  const job: Record<string, unknown> = { ...update.job };
  let since = performance.now();
  for (const part of ORBIT_PARTS) {
    const value = update.job[part];
    if (!value) continue;
    let copy = copies.get(value);
    if (!copy) {
      const fields: Record<string, unknown> = { ...value };
      for (const [key, array] of Object.entries(value)) {
        if (!(array instanceof Float64Array || array instanceof Int32Array)) continue;
        if (array.byteLength < TRANSFER_BYTES) continue;
        // a long orbit's array is megabytes: copied in chunks, between which the page may get its turn
        const own =
          array instanceof Float64Array ? new Float64Array(array.length) : new Int32Array(array.length);
        for (let at = 0; at < array.length; at += COPY_CHUNK) {
          if (performance.now() - since > SLICE_MS) {
            await yieldToBrowser();
            if (!live()) return undefined;
            since = performance.now();
          }
          own.set(array.subarray(at, at + COPY_CHUNK), at);
        }
        fields[key] = own;
        transfer.push(own.buffer);
      }
      copy = fields;
      copies.set(value, copy);
    }
    job[part] = copy;
  }
  if (transfer.length > 0) {
    // the message goes out in a task of its own: the copies before it may have used this one up
    await yieldToBrowser();
    if (!live()) return undefined;
  }
  return { update: { job: job as JobUpdate['job'], kept: update.kept }, transfer };
}

function dropPool(): void {
  for (const worker of pool ?? []) worker.terminate();
  pool = undefined;
}

/** A render's statistics summed over its parts (batches, or the passes of `coarsePasses.ts`). */
export interface Accumulator {
  backwardMax: number;
  worstBackward: number;
  flagged: number;
  steps: number;
  direct: number;
  resumed: number;
  proven: number;
  done: number;
}

export function accumulator(): Accumulator {
  return {
    backwardMax: 0,
    worstBackward: 0,
    flagged: 0,
    steps: 0,
    direct: 0,
    resumed: 0,
    proven: 0,
    done: 0,
  };
}

/** Adds a part's statistics and its `pixels` to `acc`. */
export function tally(acc: Accumulator, r: RowsResult, pixels: number): void {
  acc.backwardMax = Math.max(acc.backwardMax, r.backwardMax);
  acc.worstBackward = Math.max(acc.worstBackward, r.worstBackward);
  acc.flagged += r.flagged;
  acc.steps += r.steps;
  acc.direct += r.direct;
  acc.resumed += r.resumed ?? 0;
  acc.proven += r.proven;
  acc.done += pixels;
}

/** The per-pixel arrays of a render: the channels, and the reaches and checkpoints where the job asks. */
export interface Outputs {
  readonly pixels: Float32Array;
  readonly reach: Float32Array | undefined;
  readonly checkpoints: Float64Array | undefined;
}

function outputs(job: RowsJob): Outputs {
  const n = size(job);
  return {
    pixels: new Float32Array(n * 4),
    reach: job.reach ? new Float32Array(n) : undefined,
    checkpoints: job.horizon === undefined ? undefined : new Float64Array(n * CHECKPOINT),
  };
}

function place(
  into: Outputs,
  start: number,
  out: Float32Array,
  reach: Float32Array | undefined,
  checkpoints: Float64Array | undefined,
  acc: Accumulator,
  r: RowsResult,
): void {
  into.pixels.set(out, start * 4);
  if (into.reach && reach) into.reach.set(reach, start);
  if (into.checkpoints && checkpoints) into.checkpoints.set(checkpoints, start * CHECKPOINT);
  tally(acc, r, out.length / 4);
}

/** A render of `into`'s arrays with the statistics `acc` summed and the `workers` it took. */
export function rowsRender(into: Outputs, acc: Accumulator, workers: number): RowsRender {
  const { backwardMax, worstBackward, flagged, steps, direct, resumed, proven } = acc;
  const { pixels, reach, checkpoints } = into;
  return {
    pixels,
    ...(reach ? { reach } : {}),
    ...(checkpoints ? { checkpoints } : {}),
    backwardMax,
    worstBackward,
    flagged,
    steps,
    direct,
    proven,
    ...(resumed > 0 ? { resumed } : {}),
    workers,
  };
}

function size(job: RowsJob): number {
  return job.only?.length ?? job.width * job.height;
}

/** Whole rows for an image (about BATCH_PIXELS each), plain ranges for a list. */
function batches(job: RowsJob): [number, number][] {
  const step = job.only ? BATCH_PIXELS : Math.max(1, Math.floor(BATCH_PIXELS / job.width)) * job.width;
  const total = size(job);
  const list: [number, number][] = [];
  for (let q = 0; q < total; q += step) list.push([q, Math.min(total, q + step)]);
  return list;
}

async function inline(job: RowsJob, opts: RowsOptions): Promise<RowsRender> {
  const into = outputs(job);
  const acc = accumulator();
  for (const [start, end] of batches(job)) {
    if (opts.signal?.aborted) throw cancelled();
    const out = new Float32Array((end - start) * 4);
    const reach = into.reach?.subarray(start, end);
    const checkpoints = into.checkpoints?.subarray(start * CHECKPOINT, end * CHECKPOINT);
    const r = perturbRange(job, start, end, out, reach, checkpoints);
    place(into, start, out, undefined, undefined, acc, r);
    opts.onProgress?.(acc.done, size(job));
    await yieldToBrowser();
  }
  return rowsRender(into, acc, 0);
}

function inWorkers(job: RowsJob, opts: RowsOptions): Promise<RowsRender> {
  if (opts.signal?.aborted) return Promise.reject(cancelled());
  const all = getPool();
  const workers = all.slice(
    0,
    Math.max(1, Math.min(all.length, Math.floor(JOB_COPIES_BUDGET / jobBytes(job)))),
  );
  const id = nextId++;
  const queue = batches(job);
  const into = outputs(job);
  const acc = accumulator();
  return new Promise<RowsRender>((resolve, reject) => {
    let active = 0;
    let settled = false;
    const finish = (error?: Error): void => {
      if (settled) return;
      settled = true;
      opts.signal?.removeEventListener('abort', onAbort);
      for (const worker of workers) {
        worker.onmessage = null;
        worker.onerror = null;
      }
      if (error) {
        dropPool();
        reject(error);
      } else resolve(rowsRender(into, acc, workers.length));
    };
    const onAbort = (): void => finish(cancelled());
    opts.signal?.addEventListener('abort', onAbort, { once: true });
    const feed = (worker: Worker): void => {
      const next = queue.shift();
      if (!next) {
        if (active === 0) finish();
        return;
      }
      active++;
      const resume = job.resume?.slice(next[0] * CHECKPOINT, next[1] * CHECKPOINT);
      const range: RowsMessage = {
        type: 'range',
        id,
        start: next[0],
        end: next[1],
        ...(resume ? { resume } : {}),
      };
      worker.postMessage(range, resume ? [resume.buffer] : []);
    };
    workers.forEach((worker, k) => {
      worker.onmessage = (event: MessageEvent<RowsReply>) => {
        const reply = event.data;
        if (reply.id !== id) return;
        active--;
        if ('error' in reply) {
          finish(new Error(`perturbation worker: ${reply.error}`));
          return;
        }
        place(into, reply.start, reply.out, reply.reach, reply.checkpoints, acc, reply);
        opts.onProgress?.(acc.done, size(job));
        feed(worker);
      };
      worker.onerror = (event) => finish(new Error(`perturbation worker failed: ${event.message}`));
      // The job is copied to each worker once; its batches then cost a few numbers each. Each copy is a task
      // of its own (a long orbit's is a long structured clone), so the page gets turns between them; orbits and
      // tables a worker holds from its last job are not copied again.
      const start = async (): Promise<void> => {
        if (settled || queue.length === 0) return;
        const sent = await transferable(jobUpdate(worker, job), () => !settled);
        // the render ended, or the other workers took every batch, before this copy went out: the worker
        // holds what it held
        if (!sent || queue.length === 0) return;
        const message: RowsMessage = { type: 'job', id, ...sent.update };
        worker.postMessage(message, sent.transfer);
        noteHeld(worker, job);
        feed(worker);
      };
      if (k === 0) void start();
      else setTimeout(() => void start(), 0);
    });
  });
}

/** The job's pixels, [count, class, nu, trap] each; rejects with an AbortError when cancelled. */
export function renderRows(job: RowsJob, opts: RowsOptions = {}): Promise<RowsRender> {
  const run = (): Promise<RowsRender> =>
    typeof Worker === 'undefined' ? inline(job, opts) : inWorkers(job, opts);
  const rendered = tail.then(run, run);
  tail = rendered.catch(() => undefined);
  return rendered;
}
