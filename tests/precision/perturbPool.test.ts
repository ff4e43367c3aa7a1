import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { caseOrbit, referenceCase } from '../referenceCases.ts';
import { maxOffsetLog2 } from '../../src/precision/deepView.ts';
import { buildBla } from '../../src/precision/bla.ts';
import {
  directConstant,
  perturbRange,
  perturbRows,
  plainBla,
  rowsOrbits,
  type RowsJob,
} from '../../src/precision/perturbRows.ts';
import { FakeWorker as BaseWorker } from './fakeWorker.ts';

/**
 * A Worker stand-in that runs `perturbRange` as the real worker script does (`workers/perturbRows.worker.ts`),
 * a few milliseconds later, and records what it was sent and whether it was terminated.
 */
class FakeWorker extends BaseWorker {
  static override instances: FakeWorker[] = [];
  jobs = 0;
  batches = 0;
  #job: { id: number; job: RowsJob } | undefined;
  postMessage(message: { type: string; id: number; job?: RowsJob; start?: number; end?: number }): void {
    if (message.type === 'job') {
      this.jobs++;
      this.#job = { id: message.id, job: message.job! };
      return;
    }
    this.batches++;
    this.replyLater(2, () => {
      if (!this.#job) return undefined;
      const { start, end } = message as { start: number; end: number };
      const out = new Float32Array((end - start) * 4);
      const r = perturbRange(this.#job.job, start, end, out);
      return { id: message.id, start, end, out, ...r };
    });
  }
}

function job(width: number, height: number): RowsJob {
  const c = referenceCase('pub-m41-1e-50');
  const { geometry: g, orbit } = caseOrbit({ ...c, width, height });
  const logMaxDc = maxOffsetLog2(width, height, g);
  const bla = plainBla(buildBla(orbit.main, true, logMaxDc, 2), 'loose');
  const plain = rowsOrbits(orbit);
  return {
    mandelbrot: true,
    power: 2,
    maxiter: c.maxiter,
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
    constant: directConstant('mandelbrot', c.center),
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
    const { renderRows } = await import('../../src/precision/perturbPool.ts');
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

  it('copies the job to one worker per task, so the page gets turns between the copies', async () => {
    const { renderRows } = await import('../../src/precision/perturbPool.ts');
    const pending = renderRows(job(64, 200));
    // the render starts in a microtask: the first copy goes out then, the others in tasks of their own
    for (let k = 0; k < 5; k++) await Promise.resolve();
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([1, 0, 0]);
    await new Promise((resolve) => setTimeout(resolve, 0));
    expect(FakeWorker.instances.map((w) => w.jobs)).toEqual([1, 1, 1]);
    await pending;
  });

  it('a cancelled render terminates its workers; the next one gets fresh ones', async () => {
    const { renderRows } = await import('../../src/precision/perturbPool.ts');
    const j = job(64, 300);
    const controller = new AbortController();
    const pending = renderRows(j, { signal: controller.signal, onProgress: () => controller.abort() });
    await expect(pending).rejects.toMatchObject({ name: 'AbortError' });
    expect(FakeWorker.instances.every((w) => w.terminated)).toBe(true);
    const next = await renderRows(j);
    expect(next.workers).toBe(3);
    expect(FakeWorker.instances).toHaveLength(6);
  });

  it('a long orbit gets fewer workers rather than hundreds of megabytes of copies', async () => {
    const { renderRows } = await import('../../src/precision/perturbPool.ts');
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
