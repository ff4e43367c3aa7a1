import { describe, expect, it } from 'vitest';
import { referenceCase } from '../../support/referenceCases.ts';
import { deepChannels, type DeltaPasses } from '../../../src/precision/pipeline/deepFrame.ts';
import type { DeepPlan } from '../../../src/precision/pipeline/plan.ts';

const M41 = referenceCase('pub-m41-1e-50');

const plan: DeepPlan = {
  plane: 'parameter',
  power: 2,
  center: M41.center,
  scale: M41.scale,
  rotation: 0,
  maxiter: M41.maxiter,
  bailout: 2,
  deltas: 'double',
  correction: 'pool',
};

/** A double-delta plan never asks the GPU. */
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

describe('deep frames', () => {
  it('give a frame that differs only in its coloring the last channels, without iterating', async () => {
    const frame = { plan, width: 24, height: 14, keepTrap: false };
    const first = await deepChannels(frame, noGpu);
    expect(first.stats.precision).toBe('perturbation-f64');
    expect(first.ms).toBeGreaterThan(0);
    const again = await deepChannels({ ...frame, plan: { ...plan } }, noGpu);
    expect(again.pixels).toBe(first.pixels);
    expect(again.stats.iterateMs).toBe(0);
    expect(again.stats.referenceMs).toBe(0);
    expect(again.stats.backwardMax).toBe(first.stats.backwardMax);
    // a coloring that reads the trap channel needs it computed: a frame of its own
    const trap = await deepChannels({ ...frame, keepTrap: true }, noGpu);
    expect(trap.pixels).not.toBe(first.pixels);
    const counts = (p: Float32Array) => p.filter((_, k) => k % 4 === 0);
    expect(counts(trap.pixels)).toEqual(counts(first.pixels));
    // and a new view is computed too
    const moved = await deepChannels({ ...frame, plan: { ...plan, rotation: 0.5 } }, noGpu);
    expect(moved.stats.iterateMs).toBeGreaterThan(0);
  });
});

/**
 * Float32 passes standing for one backend's: counts from the pixel index and `offset` (two backends'
 * float32 deltas may differ in a pixel), and the frames they were asked for.
 */
function passesOf(backend: string, offset: number) {
  const asked: number[] = [];
  const passes: DeltaPasses = {
    backend,
    iterate: (frame) => {
      asked.push(frame.plan.maxiter);
      const n = frame.width * frame.height;
      const pixels = new Float32Array(4 * n);
      for (let k = 0; k < n; k++) pixels.set([(k * 37 + offset) % 500, 0, k + offset, 0], 4 * k);
      return Promise.resolve({ pixels, flagged: 0, backwardMax: 0, draws: 1, compileMs: 0, readbackMs: 0 });
    },
  };
  return { passes, asked };
}

describe('deep frames on two backends', () => {
  const gpuPlan: DeepPlan = {
    ...plan,
    center: ['-0.743643887037151', '0.131825904205330'],
    scale: '1e-12',
    maxiter: 600,
    deltas: 'plain',
    correction: 'mirror',
  };
  const frame = { plan: gpuPlan, width: 12, height: 8, keepTrap: false };

  it('never hand one backend’s float32 channels to the other’s frame, and reuse them on the same', async () => {
    const webgl2 = passesOf('webgl2', 0);
    const webgpu = passesOf('webgpu', 1);
    const first = await deepChannels(frame, webgl2.passes);
    const other = await deepChannels(frame, webgpu.passes);
    expect(webgpu.asked).toEqual([600]);
    expect(other.pixels).not.toBe(first.pixels);
    expect(other.pixels[0]).toBe(1);
    expect(first.pixels[0]).toBe(0);
    // the same backend again (a recoloring): its own channels, not iterated
    const recolored = await deepChannels(frame, webgpu.passes);
    expect(recolored.pixels).toBe(other.pixels);
    expect(webgpu.asked).toEqual([600]);
    expect(webgl2.asked).toEqual([600]);
    // and back: WebGL2's frame is computed by WebGL2's passes
    const back = await deepChannels(frame, webgl2.passes);
    expect(webgl2.asked).toEqual([600, 600]);
    expect(back.pixels[0]).toBe(0);
  });

  it('share a double-delta frame between backends: the CPU computed it alike for both', async () => {
    const doubles = {
      ...frame,
      plan: { ...gpuPlan, deltas: 'double' as const, correction: 'pool' as const },
    };
    const first = await deepChannels(doubles, passesOf('webgl2', 0).passes);
    const webgpu = passesOf('webgpu', 1);
    const again = await deepChannels(doubles, webgpu.passes);
    expect(again.pixels).toBe(first.pixels);
    expect(again.stats.iterateMs).toBe(0);
    expect(webgpu.asked).toEqual([]);
  });
});

/** `text` + `delta` of two decimal strings (`delta` in exponent form), exactly, as a decimal string. */
function addDecimal(text: string, delta: number, exp10: number): string {
  const digits = 450;
  const [int, frac = ''] = text.replace('-', '').split('.');
  const magnitude = BigInt(int! + frac.padEnd(digits, '0').slice(0, digits));
  const value =
    (text.startsWith('-') ? -magnitude : magnitude) + BigInt(delta) * 10n ** BigInt(digits + exp10);
  const sign = value < 0n ? '-' : '';
  const all = (value < 0n ? -value : value).toString().padStart(digits + 1, '0');
  return `${sign}${all.slice(0, -digits)}.${all.slice(-digits)}`;
}

describe('deep frames after a pan or a zoom', () => {
  const frame = { plan, width: 32, height: 18, keepTrap: false };
  const counts = (p: Float32Array) => Array.from(p.filter((_, k) => k % 4 === 0));
  /** the view on its own: a frame far away first, so nothing of the last reference serves it */
  async function fresh(moved: DeepPlan) {
    const far = { ...plan, center: [addDecimal(plan.center[0], 1, -20), plan.center[1]] as const };
    await deepChannels({ ...frame, plan: far }, noGpu);
    const own = await deepChannels({ ...frame, plan: moved }, noGpu);
    expect(own.orbit).not.toBe((await deepChannels({ ...frame, plan: far }, noGpu)).orbit);
    return own;
  }

  it('reuse the reference orbit and tables and give the counts of a fresh render', async () => {
    const first = await deepChannels(frame, noGpu);
    // half a screen right and a quarter down (the pixel is 1e-50 / 18)
    const panned = {
      ...plan,
      center: [addDecimal(plan.center[0], 9, -51), addDecimal(plan.center[1], -25, -52)] as const,
    };
    const moved = await deepChannels({ ...frame, plan: panned }, noGpu);
    expect(moved.orbit).toBe(first.orbit);
    expect(moved.stats.referenceMs).toBe(0);
    expect(moved.stats.blaMs).toBe(0);
    expect(moved.stats.iterateMs).toBeGreaterThan(0);
    // zoomed in 2× at the panned center: still the first reference
    const zoomed = { ...panned, scale: '5e-51' };
    const closer = await deepChannels({ ...frame, plan: zoomed }, noGpu);
    expect(closer.orbit).toBe(first.orbit);
    expect(closer.stats.referenceMs).toBe(0);
    expect(closer.stats.blaMs).toBe(0);
    const movedCounts = counts(moved.pixels);
    const closerCounts = counts(closer.pixels);
    expect(counts((await fresh(panned)).pixels)).toEqual(movedCounts);
    expect(counts((await fresh(zoomed)).pixels)).toEqual(closerCounts);
    // the pan changed the image
    expect(movedCounts).not.toEqual(counts(first.pixels));
  });

  it('take a fresh reference for a view beyond the tables’ reach', async () => {
    const first = await deepChannels(frame, noGpu);
    // three screens right
    const far = { ...plan, center: [addDecimal(plan.center[0], 17, -50), plan.center[1]] as const };
    const moved = await deepChannels({ ...frame, plan: far }, noGpu);
    expect(moved.orbit).not.toBe(first.orbit);
    expect(moved.stats.referenceMs).toBeGreaterThan(0);
  });
});
