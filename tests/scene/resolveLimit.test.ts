import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import type { Keyframe } from '../../src/document/schema.ts';
import type { ViewSize } from '../../src/plugins/types.ts';
import { probeLimit } from '../../src/scene/limitChoice.ts';
import { chooseIterations, limitView } from '../../src/scene/limitProbe.ts';
import { depthLimit, type IterationChoice } from '../../src/scene/iterationLimit.ts';
import { resolveLimit } from '../../src/scene/resolveLimit.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';
import { FakeWorker as BaseWorker } from '../support/fakeWorker.ts';
import { seahorseKeyframe } from '../support/referenceCases.ts';

/** A Worker stand-in that runs the limit worker's probe and replies a few milliseconds after. */
class FakeWorker extends BaseWorker {
  static override instances: FakeWorker[] = [];
  readonly messages: { id: number; keyframe: Keyframe; size: ViewSize }[] = [];
  postMessage(message: { id: number; keyframe: Keyframe; size: ViewSize }): void {
    this.messages.push(message);
    void probeLimit(message.keyframe, message.size).then((choice) =>
      this.replyLater(5, () => ({ id: message.id, choice })),
    );
  }
}

const SIZE = { width: 320, height: 180 };

const keyframe = seahorseKeyframe;

/** What `keyframeScene` chooses for these views when it runs the perturbation probe itself, on the main thread. */
const SYNCHRONOUS: readonly [string, number | 'auto', IterationChoice][] = [
  [
    '1e-12',
    'auto',
    { mode: 'auto', iterations: 4145, census: { points: 112, proven: 0, atLimit: 0 }, capped: false },
  ],
  [
    '1e-20',
    'auto',
    { mode: 'auto', iterations: 17630, census: { points: 112, proven: 0, atLimit: 0 }, capped: false },
  ],
  [
    '1e-30',
    'auto',
    { mode: 'auto', iterations: 58790, census: { points: 112, proven: 0, atLimit: 0 }, capped: false },
  ],
  [
    '1e-20',
    3000,
    { mode: 'fixed', iterations: 3000, census: { points: 112, proven: 0, atLimit: 112 }, capped: false },
  ],
];

describe('iteration limits resolved before the scene', () => {
  for (const [scale, iterations, expected] of SYNCHRONOUS) {
    it(`at the seahorse point at ${scale} (${iterations}) equal the synchronous probe's`, async () => {
      const kf = keyframe(scale, iterations);
      const limit = await resolveLimit(kf, SIZE);
      expect(limit).toEqual(expected);
      const spec = keyframeScene(kf, SIZE, undefined, undefined, limit);
      expect(spec.limit).toEqual(expected);
      expect(spec.iterations).toBe(expected.iterations);
      expect(spec.deep!.maxiter).toBe(expected.iterations);
    }, 60_000);
  }

  it('leave a light probe to the scene, which probes it itself; a heavy one of a view doubles resolve is resolved', async () => {
    // the full view: auto's probe from its floor is a few million point-iterations at most
    const full = keyframe('3');
    expect(await resolveLimit(full, SIZE)).toBeUndefined();
    expect(keyframeScene(full, SIZE).limit?.mode).toBe('auto');
    // a high fixed limit's census, and the raises of a view far below the full one, run apart
    for (const kf of [keyframe('3', 20_000), keyframe('1e-9')]) {
      const limit = await resolveLimit(kf, SIZE);
      expect(limit).toEqual(chooseIterations(limitView(kf, SIZE)!));
      expect(limit?.census.points).toBeGreaterThan(0);
      // the scene leaves it unprobed (the start limit, no census) unless given it
      expect(keyframeScene(kf, SIZE).limit).toBeUndefined();
      expect(keyframeScene(kf, SIZE, undefined, undefined, limit).iterations).toBe(limit!.iterations);
    }
  });

  it('keep the scene from perturbing: a deep view not resolved starts at its depth, with no census', () => {
    const spec = keyframeScene(keyframe('1e-25'), SIZE);
    expect(spec.limit).toBeUndefined();
    expect(spec.iterations).toBe(depthLimit(Math.log2(1e-25)));
    expect(spec.iterations).toBeGreaterThan(1000);
  });

  it('reject a signal that already fired', async () => {
    const stop = new AbortController();
    stop.abort();
    await expect(resolveLimit(keyframe('1e-20'), SIZE, stop.signal)).rejects.toMatchObject({
      name: 'AbortError',
    });
  });
});

describe('iteration limits in a worker', () => {
  beforeEach(() => {
    FakeWorker.instances = [];
    vi.stubGlobal('Worker', FakeWorker);
    vi.resetModules();
  });
  afterEach(() => vi.unstubAllGlobals());

  it('equal the inline ones, sent as the keyframe and size, and cached', async () => {
    const { resolveLimit: inWorker } = await import('../../src/scene/resolveLimit.ts');
    const kf = keyframe('1e-20');
    expect(await inWorker(kf, SIZE)).toEqual(SYNCHRONOUS[1]![2]);
    expect(FakeWorker.instances).toHaveLength(1);
    expect(FakeWorker.instances[0]!.messages.map((m) => m.size)).toEqual([SIZE]);
    // a light probe never reaches the worker; the same deep view again is answered from the cache
    expect(await inWorker(keyframe('3'), SIZE)).toBeUndefined();
    expect(await inWorker(kf, SIZE)).toEqual(SYNCHRONOUS[1]![2]);
    expect(FakeWorker.instances[0]!.messages).toHaveLength(1);
  }, 60_000);

  it('stop the worker when the frame that asked is superseded, and start afresh after', async () => {
    const { resolveLimit: inWorker } = await import('../../src/scene/resolveLimit.ts');
    const stop = new AbortController();
    const asked = inWorker(keyframe('1e-12'), SIZE, stop.signal);
    stop.abort();
    await expect(asked).rejects.toMatchObject({ name: 'AbortError' });
    expect(FakeWorker.instances[0]!.terminated).toBe(true);
    expect(await inWorker(keyframe('1e-12'), SIZE)).toEqual(SYNCHRONOUS[0]![2]);
    expect(FakeWorker.instances).toHaveLength(2);
  }, 60_000);
});
