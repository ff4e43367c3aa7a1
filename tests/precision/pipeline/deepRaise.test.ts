import { describe, expect, it } from 'vitest';
import { referenceCase, SEAHORSE } from '../../support/referenceCases.ts';
import {
  deepChannels,
  type DeepChannels,
  type DeepFrame,
  type DeepRaised,
  type DeltaPasses,
  type PixelCensus,
} from '../../../src/precision/pipeline/deepFrame.ts';
import type { DeepPlan } from '../../../src/precision/pipeline/plan.ts';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { formulaCase } from '../../support/formulaCases.ts';

/** A double-delta plan never asks the GPU. */
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

const base = { rotation: 0, bailout: 2, deltas: 'double', correction: 'pool' } as const;

const seahorse = (scale: string, maxiter: number): DeepPlan => ({
  ...base,
  plane: 'parameter',
  power: 2,
  center: SEAHORSE,
  scale,
  maxiter,
});

/** A raise through `limits` while any pixel is at the limit; the censuses it was handed. */
function raiseThrough(limits: readonly number[]) {
  const censuses: PixelCensus[] = [];
  const raise = (census: PixelCensus): DeepRaised | undefined => {
    censuses.push(census);
    const next = limits[censuses.length - 1];
    if (next === undefined || census.atLimit === 0) return undefined;
    return { plan: { ...current, maxiter: next }, gpu: noGpu };
  };
  let current: DeepPlan;
  return {
    censuses,
    raise: (plan: DeepPlan) => {
      current = plan;
      return raise;
    },
  };
}

/** Pixels whose channels differ (bitwise, NaN equal to itself), the first few, as "k: a ≠ b". */
function mismatches(a: Float32Array, b: Float32Array): string[] {
  const out: string[] = [];
  for (let k = 0; k < a.length && out.length < 5; k++) {
    if (!Object.is(a[k], b[k])) out.push(`${k >> 2}.${k & 3}: ${a[k]} ≠ ${b[k]}`);
  }
  return out;
}

/** A frame far from every test view, so nothing of the last frame or reference serves the next. */
const elsewhere: DeepFrame = {
  plan: { ...seahorse('1e-3', 200), center: ['0.3', '0.5'] },
  width: 8,
  height: 8,
  keepTrap: false,
};

/** The frame computed at `plan`'s limit from the start. */
async function single(frame: DeepFrame, plan: DeepPlan): Promise<DeepChannels> {
  await deepChannels(elsewhere, noGpu);
  return deepChannels({ ...frame, plan }, noGpu);
}

/** Raises `frame` through `limits`, then checks it against the final limit's frame computed whole. */
async function raisedEqualsSingle(frame: DeepFrame, limits: readonly number[]) {
  await deepChannels(elsewhere, noGpu);
  const r = raiseThrough(limits);
  const raised = await deepChannels(frame, noGpu, { raiseLimit: r.raise(frame.plan) });
  const whole = await single(frame, raised.plan);
  expect(raised.plan.maxiter).toBeGreaterThan(frame.plan.maxiter);
  expect(raised.raisedFrom).toBe(frame.plan.maxiter);
  expect(mismatches(raised.pixels, whole.pixels)).toEqual([]);
  expect(raised.census).toEqual(whole.census);
  return { raised, whole, censuses: r.censuses };
}

describe('raising the limit of a double-delta frame', () => {
  const size = { width: 64, height: 36, keepTrap: false };

  it('gives the counts of a frame at the final limit, iterating only the pixels at the limit again', async () => {
    // 1e-14: counts from about 3,100 to 7,900, so a limit of 5,000 leaves many near it and many past it
    const frame = { ...size, plan: seahorse('1e-14', 5000) };
    const { raised, censuses } = await raisedEqualsSingle(frame, [10_000]);
    const [before, after] = censuses;
    expect(before!.atLimit).toBeGreaterThan(100);
    expect(after!.atLimit).toBeLessThan(before!.atLimit);
    // the reference ran to the old limit: its orbit was run on to the new one
    expect(raised.orbit.main.length).toBe(10_001);
    // and the escaped pixels whose reach the new limit attains
    expect(raised.stats.reiterated).toBeGreaterThan(before!.atLimit);
    expect(raised.stats.reiterated).toBeLessThan(size.width * size.height);
    // most from where the lower limit left them (their paths part there or later)
    expect(raised.stats.resumed).toBeGreaterThan(0);
  });

  it('at the issue’s depths, through several doublings', async () => {
    for (const [scale, start] of [
      ['1e-12', 1500],
      ['1e-20', 6000],
      ['1e-30', 16_000],
    ] as const) {
      const frame = { ...size, plan: seahorse(scale, start) };
      const { raised, censuses } = await raisedEqualsSingle(frame, [2 * start, 4 * start, 8 * start]);
      expect(censuses.length).toBeGreaterThan(2);
      if (scale === '1e-30') expect(raised.stats.resumed).toBeGreaterThan(raised.stats.reiterated! / 4);
      expect(raised.census.atLimit).toBeLessThan(censuses[0]!.atLimit);
    }
  });

  it('at a view doubles resolve, counts the pixels it proved bounded, and a raise never iterates them again', async () => {
    // 4.6e-6: a period-39 minibrot and its satellites, interior near the boundary that 3000 iterations do not
    // all settle
    const frame = { ...size, plan: seahorse('4.6e-6', 3000) };
    const { raised, censuses } = await raisedEqualsSingle(frame, [6000, 12_000]);
    const [first] = censuses;
    expect(first!.provesNone).toBeUndefined();
    expect(first!.proven).toBeGreaterThan(size.width * size.height * 0.1);
    let bounded = 0;
    for (let k = 0; k < raised.pixels.length; k += 4) if (raised.pixels[k]! < 0) bounded++;
    expect(raised.census.proven + raised.census.atLimit).toBe(bounded);
    expect(raised.census.proven).toBeGreaterThanOrEqual(first!.proven);
    // only pixels at the limit or whose path the raise changes are iterated again: not the proven ones
    expect(raised.stats.reiterated).toBeLessThan(size.width * size.height - first!.proven);
    // deeper than doubles place c within the backward error's budget, a frame proves nothing
    const deep = await deepChannels({ ...size, plan: seahorse('1e-14', 3000) }, noGpu);
    expect(deep.census.provesNone).toBe(true);
  });

  it('keeps a reference that escaped before the old limit and continues against it', async () => {
    // this center escapes after about 13,000 iterations
    const center = ['-0.74364388703715870475219', '0.13182590420531197049313'] as const;
    const frame = { ...size, plan: { ...seahorse('1e-20', 14_000), center } };
    const first = await deepChannels(frame, noGpu);
    expect(first.orbit.main.length - 1).toBeLessThan(14_000);
    expect(first.census.atLimit).toBeGreaterThan(0);
    const { raised } = await raisedEqualsSingle(frame, [28_000]);
    expect(raised.orbit.main.length).toBe(first.orbit.main.length);
  });

  it('on the dynamical plane, for a higher power, and with the trap channel and coarse passes', async () => {
    const julia: DeepPlan = {
      ...base,
      plane: 'dynamical',
      power: 2,
      c: [-0.8, 0.156],
      center: ['0.1', '0.05'],
      scale: '0.01',
      maxiter: 60,
    };
    const dynamical = await raisedEqualsSingle({ ...size, plan: julia }, [120, 240, 480]);
    expect(dynamical.censuses[1]!.atLimit).toBeLessThan(dynamical.censuses[0]!.atLimit);
    const cubic: DeepPlan = {
      ...base,
      plane: 'parameter',
      power: 3,
      center: ['0.385', '0'],
      scale: '1e-5',
      maxiter: 1000,
    };
    const { censuses } = await raisedEqualsSingle({ ...size, plan: cubic }, [2000, 4000]);
    expect(censuses[1]!.atLimit).toBeLessThan(censuses[0]!.atLimit);
    // a frame shown as it fills in: its coarse images are the first limit's, its channels the last one's
    const coarse: number[] = [];
    const frame = { ...size, keepTrap: true, plan: seahorse('1e-14', 5000) };
    await deepChannels(elsewhere, noGpu);
    const r = raiseThrough([10_000]);
    const shown = await deepChannels(frame, noGpu, {
      raiseLimit: r.raise(frame.plan),
      onCoarse: (image) => coarse.push(image.step),
    });
    expect(coarse.length).toBeGreaterThan(0);
    const whole = await single(frame, shown.plan);
    expect(mismatches(shown.pixels, whole.pixels)).toEqual([]);
  });

  it('hands a recoloring the raised channels when its raise answers alike, and stays cancellable', async () => {
    const frame = { ...size, plan: seahorse('1e-14', 5000) };
    await deepChannels(elsewhere, noGpu);
    const first = await deepChannels(frame, noGpu, { raiseLimit: raiseThrough([10_000]).raise(frame.plan) });
    const r = raiseThrough([10_000]);
    const again = await deepChannels(frame, noGpu, { raiseLimit: r.raise(frame.plan) });
    expect(again.pixels).toBe(first.pixels);
    expect(again.stats.iterateMs).toBe(0);
    // the raise was asked again, so a caller learns the limit the frame ends at
    expect(r.censuses.length).toBe(2);
    // the final limit's frame is the same
    expect((await deepChannels({ ...frame, plan: first.plan }, noGpu)).pixels).toBe(first.pixels);
    // a raise that answers otherwise gets its own frame
    const other = await deepChannels(frame, noGpu, { raiseLimit: raiseThrough([7000]).raise(frame.plan) });
    expect(other.plan.maxiter).toBe(7000);
    expect(other.pixels).not.toBe(first.pixels);
    // cancelled while it raises: the frame rejects with the render's AbortError
    await deepChannels(elsewhere, noGpu);
    const control = new AbortController();
    const raise = raiseThrough([10_000, 20_000]).raise(frame.plan);
    const cancelled = deepChannels(frame, noGpu, {
      signal: control.signal,
      raiseLimit: (census) => {
        control.abort();
        return raise(census);
      },
    });
    await expect(cancelled).rejects.toThrow('render cancelled');
  });

  it('lets a raise that answers no higher limit end the frame where it is', async () => {
    const M41 = referenceCase('pub-m41-1e-50');
    const plan: DeepPlan = {
      ...base,
      plane: 'parameter',
      power: 2,
      center: M41.center,
      scale: M41.scale,
      maxiter: 5000,
    };
    const seen: PixelCensus[] = [];
    const channels = await deepChannels({ ...size, plan }, noGpu, {
      raiseLimit: (census) => {
        seen.push(census);
        return { plan: { ...plan, maxiter: 4000 }, gpu: noGpu };
      },
    });
    expect(seen).toEqual([{ points: size.width * size.height, proven: 0, atLimit: 0, provesNone: true }]);
    expect(channels.plan.maxiter).toBe(5000);
    expect(channels.raisedFrom).toBeUndefined();
  });
});

describe('raising the limit of a GPU-delta frame or a map frame', () => {
  it('computes the view again at each raised limit, with that limit’s passes, where the passes keep nothing', async () => {
    const calls: [string, number][] = [];
    /** passes whose counts depend on the pixel alone, cut at the plan's limit */
    const passes = (name: string): DeltaPasses => ({
      backend: 'counting',
      iterate: (frame) => {
        calls.push([name, frame.plan.maxiter]);
        const n = frame.width * frame.height;
        const pixels = new Float32Array(4 * n);
        for (let k = 0; k < n; k++) {
          const count = (k * 7919) % 3000;
          const bounded = count > frame.plan.maxiter;
          pixels.set([bounded ? -1 : count, bounded ? 1 : 0, bounded ? -1 : count, 0], 4 * k);
        }
        return Promise.resolve({ pixels, flagged: 0, backwardMax: 0, draws: 1, compileMs: 0, readbackMs: 0 });
      },
    });
    const plan: DeepPlan = { ...seahorse('1e-12', 1000), deltas: 'plain' };
    const frame = { plan, width: 16, height: 9, keepTrap: false };
    const raised = await deepChannels(frame, passes('first'), {
      raiseLimit: (census) =>
        census.atLimit > 0
          ? { plan: { ...plan, maxiter: 2 * (calls.at(-1)?.[1] ?? 0) }, gpu: passes('raised') }
          : undefined,
    });
    expect(calls).toEqual([
      ['first', 1000],
      ['raised', 2000],
      ['raised', 4000],
    ]);
    expect(raised.census.atLimit).toBe(0);
    expect(raised.raisedFrom).toBe(1000);
    expect(raised.stats.reiterated).toBe(2 * 16 * 9);
    const single = await deepChannels({ ...frame, plan: raised.plan }, passes('single'));
    // the frame cache keys the final limit: the single frame is the raised one
    expect(single.pixels).toBe(raised.pixels);
    expect(calls.length).toBe(3);
  });

  it('gives a formula’s map frame the counts of a frame at the final limit, continuing its pixels', async () => {
    const size = { width: 64, height: 36, keepTrap: true };
    const points = size.width * size.height;
    /** The case's map at `maxiter`, raised through `limits`: checked against the final limit's frame. */
    const raisedCase = (id: string, maxiter: number, limits: readonly number[]) => {
      const c = formulaCase(id);
      const plan: DeepPlan = {
        ...base,
        plane: 'parameter',
        power: 2,
        center: c.center,
        scale: c.scale,
        maxiter,
        bailout: c.bailout,
        steps: formulaForm(c.formula).formula.steps,
      };
      return raisedEqualsSingle({ ...size, plan }, limits);
    };
    const escapedIn = (pixels: Float32Array, after: number, by: number) => {
      let n = 0;
      for (let k = 0; k < pixels.length; k += 4) if (pixels[k]! > after && pixels[k]! <= by) n++;
      return n;
    };

    // A hybrid, every pixel past 160 and most within a few steps of a skip 160 refused: continued from
    // their checkpoints before it (from their states at the limit instead, 98 channels differ)
    const early = await raisedCase('hybrid-1e-20', 160, [200, 240]);
    expect(early.censuses[0]!.atLimit).toBe(points);
    expect(early.raised.stats.resumed).toBe(2 * points);
    expect(early.raised.stats.reiterated).toBe(2 * points);
    // from 320, against a longer-lasting reference than 240's: its last pixels at the limit escape by 400
    const late = await raisedCase('hybrid-1e-20', 320, [400]);
    const [atLimit320] = late.censuses;
    expect(atLimit320!.atLimit).toBeGreaterThan(0);
    expect(late.raised.census.atLimit).toBe(0);
    expect(escapedIn(late.raised.pixels, 320, 400)).toBe(atLimit320!.atLimit);
    expect(late.raised.stats.resumed).toBe(atLimit320!.atLimit);

    // Burning Ship: against the same reference, only the pixels at the limit (some escape after it) go on
    const ship = await raisedCase('ship-1e-12', 200, [240]);
    const [first] = ship.censuses;
    expect(escapedIn(ship.raised.pixels, 200, 240)).toBeGreaterThan(0);
    expect(ship.raised.stats.resumed).toBe(first!.atLimit);
    expect(ship.raised.stats.reiterated).toBe(first!.atLimit);
  });
});

describe('a pixel’s reach', () => {
  it('bounds the limits at which it ends as it did, and a doubled limit does change escaped pixels', async () => {
    const { doubleDeltaChannels } = await import('../../../src/precision/pipeline/doubleDeltas.ts');
    const { referenceOrbit } = await import('../../../src/precision/orbit/referenceOrbit.ts');
    const { pixelGeometry } = await import('../../../src/precision/pipeline/view.ts');
    for (const limit of [4321, 6100]) {
      const plan = seahorse('1e-14', limit);
      const view = { center: plan.center, scale: plan.scale, rotation: 0, width: 64, height: 36 };
      const bits = pixelGeometry(view).bits;
      const at = async (maxiter: number) => {
        const orbit = referenceOrbit({
          plane: 'parameter',
          power: 2,
          center: plan.center,
          maxiter,
          bailout: 2,
          bits,
        });
        const channels = await doubleDeltaChannels(view, { ...plan, maxiter }, orbit, true, {}, undefined, {
          keep: true,
        });
        return channels.state!;
      };
      const low = await at(limit);
      const high = await at(2 * limit);
      let changed = 0;
      const unforeseen: number[] = [];
      for (let k = 0; k < low.looseReach.length; k++) {
        const same = [0, 1, 2, 3].every((c) => Object.is(low.loose[4 * k + c], high.loose[4 * k + c]));
        if (low.loose[4 * k]! < 0) expect(low.looseReach[k]).toBe(limit);
        else if (!same) {
          changed++;
          if (low.looseReach[k]! > 2 * limit) unforeseen.push(k);
        }
      }
      // escaped pixels whose path a higher limit changes (a skip the old one refused, a direct phase's
      // budget): iterating again only those at the limit would not give the higher limit's frame
      expect(changed).toBeGreaterThan(10);
      expect(unforeseen).toEqual([]);
    }
  });
});
