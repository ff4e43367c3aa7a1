import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { caseOrbit, referenceCase } from '../../support/referenceCases.ts';
import { maxOffsetLog2 } from '../../../src/precision/pipeline/view.ts';
import { buildBla } from '../../../src/precision/bla/linearBla.ts';
import {
  applyJobUpdate,
  directConstant,
  ORBIT_PARTS,
  type JobUpdate,
  type OrbitPart,
  type RowsJob,
} from '../../../src/precision/kernels/rowsJob.ts';
import { CHECKPOINT, perturbRange, perturbRows } from '../../../src/precision/kernels/doubleRows.ts';
import { plainBla, rowsOrbits } from '../../../src/precision/bla/plain.ts';
import { FakeWorker as BaseWorker } from '../../support/fakeWorker.ts';

/**
 * A Worker stand-in that runs `perturbRange` as the real worker script does (`workers/perturbRows.worker.ts`),
 * a few milliseconds later, and records what it was sent and whether it was terminated.
 */
class FakeWorker extends BaseWorker {
  static override instances: FakeWorker[] = [];
  jobs = 0;
  batches = 0;
  /** the orbit parts each job message carried */
  sentParts: OrbitPart[][] = [];
  /** per job message, the buffers it transferred */
  transferred: ArrayBuffer[][] = [];
  /** per job message, whether it carried checkpoints to resume from (they go with the ranges) */
  sentResume: boolean[] = [];
  #job: RowsJob | undefined;
  get job(): RowsJob | undefined {
    return this.#job;
  }
  postMessage(
    message: { type: string; id: number; start?: number; end?: number } & Partial<JobUpdate>,
    transfer: ArrayBuffer[] = [],
  ): void {
    if (message.type === 'job') {
      this.jobs++;
      this.transferred.push(transfer);
      const update = { job: message.job!, kept: message.kept! };
      this.sentParts.push(ORBIT_PARTS.filter((part) => part in update.job));
      this.sentResume.push('resume' in update.job);
      this.#job = applyJobUpdate(update, this.#job);
      return;
    }
    this.batches++;
    this.replyLater(2, () => {
      if (!this.#job) return undefined;
      const { start, end, resume } = message as { start: number; end: number; resume?: Float64Array };
      const out = new Float32Array((end - start) * 4);
      const reach = this.#job.reach ? new Float32Array(end - start) : undefined;
      const checkpoints =
        this.#job.horizon === undefined ? undefined : new Float64Array((end - start) * CHECKPOINT);
      const r = perturbRange(this.#job, start, end, out, reach, checkpoints, resume);
      return {
        id: message.id,
        start,
        end,
        out,
        ...(reach ? { reach } : {}),
        ...(checkpoints ? { checkpoints } : {}),
        ...r,
      };
    });
  }
}

const M41 = referenceCase('pub-m41-1e-50');

/** pub-m41-1e-50 at a size: its orbit and BLA table, built once a size (the tests only read them). */
const builds = new Map<string, ReturnType<typeof build>>();
function build(width: number, height: number) {
  const { geometry: g, orbit } = caseOrbit({ ...M41, width, height });
  return { g, orbit, table: buildBla(orbit.main, true, maxOffsetLog2(width, height, g), 2) };
}
function built(width: number, height: number): ReturnType<typeof build> {
  const key = `${width}×${height}`;
  let b = builds.get(key);
  if (!b) builds.set(key, (b = build(width, height)));
  return b;
}

function job(width: number, height: number): RowsJob {
  const { g, orbit, table } = built(width, height);
  const bla = plainBla(table, 'loose');
  const plain = rowsOrbits(orbit);
  return {
    parameterPlane: true,
    power: 2,
    maxiter: M41.maxiter,
    bailout: 2,
    width,
    height,
    pixel: g.mant * 2 ** g.exp,
    cos: 1,
    sin: 0,
    main: plain.main,
    rebase: plain.rebase,
    blaMain: bla,
    blaRebase: bla,
    keepTrap: false,
    constant: directConstant('parameter', M41.center),
  };
}

describe('the row pool with workers', () => {
  beforeEach(() => {
    FakeWorker.instances = [];
    vi.stubGlobal('Worker', FakeWorker);
    vi.stubGlobal('navigator', { hardwareConcurrency: 3 });
    vi.resetModules();
  });
  afterEach(() => vi.unstubAllGlobals());

  it('hands batches to every worker and assembles the image a single call would give', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const j = job(64, 200);
    const whole = new Float32Array(64 * 200 * 4);
    perturbRows(j, 0, 200, whole);
    const progress: number[] = [];
    const r = await renderRows(j, { onProgress: (done) => progress.push(done) });
    expect(r.workers).toBe(3);
    expect(r.pixels).toEqual(whole);
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([1, 1, 1]);
    // 200 rows in batches of 64 rows: 4 batches over 3 workers, each worker used
    expect(FakeWorker.instances.reduce((n, w) => n + w.batches, 0)).toBe(4);
    expect(FakeWorker.instances.every((w) => w.batches >= 1)).toBe(true);
    expect(progress.at(-1)).toBe(64 * 200);
    // the workers stay for the next render, which may list its pixels
    const only = Int32Array.from([5, 64 * 100 + 7, 64 * 199 + 63]);
    const listed = await renderRows({ ...j, only });
    expect(FakeWorker.instances).toHaveLength(3);
    only.forEach((p, q) =>
      expect(listed.pixels.subarray(4 * q, 4 * q + 4)).toEqual(whole.subarray(4 * p, 4 * p + 4)),
    );
  });

  it('resumes listed pixels from checkpoints sent with their ranges, as one call over them does', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const n = 64 * 200;
    // a limit inside the view's counts: part of it still runs there
    const low: RowsJob = { ...job(64, 200), maxiter: 405, reach: true, horizon: 810 };
    const out = new Float32Array(4 * n);
    const checkpoints = new Float64Array(n * CHECKPOINT);
    perturbRange(low, 0, n, out, new Float32Array(n), checkpoints);
    const running = Array.from({ length: n }, (_, k) => k).filter((k) => out[4 * k]! < 0);
    // more than one batch of listed pixels
    expect(running.length).toBeGreaterThan(4096);
    const only = Int32Array.from(running);
    const resume = new Float64Array(only.length * CHECKPOINT);
    only.forEach((k, q) =>
      resume.set(checkpoints.subarray(k * CHECKPOINT, (k + 1) * CHECKPOINT), q * CHECKPOINT),
    );
    const high: RowsJob = { ...low, maxiter: 810, horizon: 1620, only, resume };
    const expected = {
      pixels: new Float32Array(4 * only.length),
      reach: new Float32Array(only.length),
      checkpoints: new Float64Array(only.length * CHECKPOINT),
    };
    const one = perturbRange(high, 0, only.length, expected.pixels, expected.reach, expected.checkpoints);
    expect(one.resumed).toBeGreaterThan(0);
    const r = await renderRows(high);
    expect(r.pixels).toEqual(expected.pixels);
    expect(r.reach).toEqual(expected.reach);
    expect(r.checkpoints).toEqual(expected.checkpoints);
    expect(r.resumed).toBe(one.resumed);
    expect(FakeWorker.instances.flatMap((w) => w.sentResume)).not.toContain(true);
    // and a pixel resumed ends as one iterated from its start at the higher limit
    const fresh = new Float32Array(4 * only.length);
    perturbRange({ ...low, maxiter: 810, only }, 0, only.length, fresh);
    expect(r.pixels).toEqual(fresh);
  });

  it('sends a worker the orbits and tables of a job only where they differ from its last one', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const j = job(64, 200);
    const whole = new Float32Array(64 * 200 * 4);
    perturbRows(j, 0, 200, whole);
    await renderRows(j);
    expect(FakeWorker.instances.map((w) => w.sentParts[0])).toEqual(
      FakeWorker.instances.map(() => ['main', 'rebase', 'blaMain', 'blaRebase']),
    );
    // the same view again (a recoloring): nothing large is copied, and the pixels are the same
    const again = await renderRows({ ...j, keepTrap: true });
    expect(FakeWorker.instances.map((w) => w.sentParts[1])).toEqual(FakeWorker.instances.map(() => []));
    for (let p = 0; p < 64 * 200; p++) expect(again.pixels[4 * p]).toBe(whole[4 * p]);
    // the correction of listed pixels with other tables: the orbits stay, the tables go
    const strict = plainBla(built(64, 200).table, 'strict');
    const only = Int32Array.from([3, 64 * 60 + 9]);
    const listed = await renderRows({ ...j, blaMain: strict, blaRebase: strict, only });
    // one batch: the first worker free takes it
    const correcting = FakeWorker.instances.filter((w) => w.sentParts.length === 3);
    expect(correcting.map((w) => w.sentParts[2])).toEqual([['blaMain', 'blaRebase']]);
    const direct = new Float32Array(only.length * 4);
    perturbRange({ ...j, blaMain: strict, blaRebase: strict, only }, 0, only.length, direct);
    expect(listed.pixels).toEqual(direct);
  });

  it('a worker asked to keep parts of a job it never had says so', () => {
    expect(() => applyJobUpdate({ job: job(8, 8), kept: ['main'] }, undefined)).toThrow(
      'the job keeps main of a job this worker never had',
    );
  });

  it('copies the job to one worker per task, so the page gets turns between the copies', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const pending = renderRows(job(64, 200));
    // the render starts in a microtask: the first copy goes out then, the others in tasks of their own
    for (let k = 0; k < 5; k++) await Promise.resolve();
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([1, 0, 0]);
    await new Promise((resolve) => setTimeout(resolve, 0));
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([1, 1, 1]);
    await pending;
  });

  it('a cancelled render terminates its workers; the next one gets fresh ones', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const j = job(64, 300);
    const controller = new AbortController();
    const pending = renderRows(j, { signal: controller.signal, onProgress: () => controller.abort() });
    await expect(pending).rejects.toMatchObject({ name: 'AbortError' });
    expect(FakeWorker.instances.every((w) => w.terminated)).toBe(true);
    const next = await renderRows(j);
    expect(next.workers).toBe(3);
    expect(FakeWorker.instances).toHaveLength(6);
    // fresh workers hold nothing: each gets the whole job
    expect(FakeWorker.instances.slice(3).map((w) => w.sentParts[0]!.length)).toEqual([4, 4, 4]);
  });

  it('copies large arrays in tasks of their own and transfers the copies, a shared orbit once', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const j = job(16, 16);
    // 2.4 MB arrays: above the size a job message clones
    const n = 300_000;
    const x = new Float64Array(n);
    const y = new Float64Array(n);
    x.set(j.main.x);
    y.set(j.main.y);
    const orbit = { length: j.main.length, x, y };
    const pending = renderRows({ ...j, main: orbit, rebase: orbit });
    for (let k = 0; k < 5; k++) await Promise.resolve();
    // not even the first worker's job is out within the render's first task
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([0, 0, 0]);
    const r = await pending;
    // one batch: the first worker takes it, and the others are sent nothing
    const busy = FakeWorker.instances.filter((w) => w.jobs > 0);
    expect(busy).toHaveLength(1);
    for (const worker of busy) {
      expect(worker.transferred).toHaveLength(1);
      expect(worker.transferred[0]).toHaveLength(2);
      const held = worker.job!;
      expect(held.rebase).toBe(held.main);
      expect(held.main.x).not.toBe(x);
      expect(held.main.x).toEqual(x);
      expect(worker.transferred[0]).toContain(held.main.x.buffer);
    }
    // the pixels of the job as a single call computes them
    const direct = new Float32Array(16 * 16 * 4);
    perturbRange({ ...j, main: orbit, rebase: orbit }, 0, 16 * 16, direct);
    expect(r.pixels).toEqual(direct);
  });

  it('a long orbit gets fewer workers rather than hundreds of megabytes of copies', async () => {
    const { renderRows } = await import('../../../src/precision/pipeline/rowPool.ts');
    const j = job(8, 8);
    // 120 MB of orbit per copy: two copies fit the pool's budget, three do not
    const n = 7_500_000;
    const x = new Float64Array(n);
    const y = new Float64Array(n);
    x.set(j.main.x);
    y.set(j.main.y);
    const orbit = { length: j.main.length, x, y };
    const r = await renderRows({ ...j, main: orbit, rebase: orbit });
    expect(r.workers).toBe(2);
  });
});
