import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import type { OrbitRequest } from '../../../src/precision/orbit/referenceOrbit.ts';
import { referenceOrbit } from '../../../src/precision/orbit/referenceOrbit.ts';
import { FakeWorker as BaseWorker } from '../../support/fakeWorker.ts';

/** A Worker stand-in that answers orbit requests after a few milliseconds, and records terminations. */
class FakeWorker extends BaseWorker {
  static override instances: FakeWorker[] = [];
  postMessage(message: { id: number; request: OrbitRequest }): void {
    this.replyLater(20, () => ({ id: message.id, orbit: referenceOrbit(message.request) }));
  }
}

const request: OrbitRequest = {
  plane: 'parameter',
  power: 2,
  center: ['-0.75', '0.1'],
  maxiter: 100,
  bailout: 2,
  bits: 64,
};

describe('reference orbits shared between renders', () => {
  beforeEach(() => {
    FakeWorker.instances = [];
    vi.stubGlobal('Worker', FakeWorker);
    vi.resetModules();
  });
  afterEach(() => vi.unstubAllGlobals());

  it('cancelling one of two renders that share an orbit leaves the other its orbit', async () => {
    const { computeReferenceOrbit } = await import('../../../src/precision/orbit/orbitClient.ts');
    const first = new AbortController();
    const a = computeReferenceOrbit(request, first.signal);
    const b = computeReferenceOrbit(request);
    first.abort();
    await expect(a).rejects.toMatchObject({ name: 'AbortError' });
    const orbit = await b;
    expect(orbit.main.length).toBeGreaterThan(10);
    expect(FakeWorker.instances[0]!.terminated).toBe(false);
  });

  it('the computation stops once every render waiting for it has cancelled', async () => {
    const { computeReferenceOrbit } = await import('../../../src/precision/orbit/orbitClient.ts');
    const x = new AbortController();
    const y = new AbortController();
    const a = computeReferenceOrbit(request, x.signal);
    const b = computeReferenceOrbit(request, y.signal);
    x.abort();
    expect(FakeWorker.instances[0]!.terminated).toBe(false);
    y.abort();
    await expect(a).rejects.toMatchObject({ name: 'AbortError' });
    await expect(b).rejects.toMatchObject({ name: 'AbortError' });
    expect(FakeWorker.instances[0]!.terminated).toBe(true);
    // a later render starts afresh on a new worker instead of the cancelled job
    const again = await computeReferenceOrbit(request);
    expect(again.main.length).toBeGreaterThan(10);
    expect(FakeWorker.instances).toHaveLength(2);
  });
});
