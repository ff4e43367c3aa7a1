import { describe, expect, it } from 'vitest';
import {
  AUTO_AT_LIMIT_SHARE,
  AUTO_LIMIT_CAP,
  AUTO_LIMIT_FLOOR,
  atLimitShare,
  autoChoice,
  depthLimit,
  describeLimit,
  fixedChoice,
  limitNotice,
  limitReport,
  type LimitProbe,
  type PointEnd,
} from '../../src/scene/iterationLimit.ts';

/**
 * A probe over points with known true counts (Infinity: never escapes, 'proven': shown bounded) that resumes
 * each point from where it stopped, counting the iterations it spends.
 */
function fakeProbe(truth: readonly (number | 'proven')[]) {
  const asked: number[][] = [];
  const reached = new Map<number, number>();
  let work = 0;
  const probe: LimitProbe = (limit, indices) => {
    asked.push([limit, indices.length]);
    return indices.map((k): PointEnd => {
      const t = truth[k]!;
      if (t === 'proven') return 'proven';
      work += Math.min(t, limit) - (reached.get(k) ?? 0);
      reached.set(k, limit);
      return t <= limit ? t : 'limit';
    });
  };
  return { probe, asked, work: () => work };
}

/** Counts spread evenly over [lo, hi]. */
function spread(n: number, lo: number, hi: number): number[] {
  return Array.from({ length: n }, (_, k) => Math.round(lo + ((hi - lo) * k) / (n - 1)));
}

describe('depthLimit', () => {
  it('is the floor at the full view and grows with the octaves of zoom', () => {
    expect(depthLimit(Math.log2(3))).toBe(AUTO_LIMIT_FLOOR);
    expect(depthLimit(Math.log2(100))).toBe(AUTO_LIMIT_FLOOR);
    const at20 = depthLimit(Math.log2(1e-20));
    const at30 = depthLimit(Math.log2(1e-30));
    expect(at20).toBeGreaterThan(AUTO_LIMIT_FLOOR);
    // linear in −log₂(scale): ten more decades add the same as the ten before
    expect(at30 - at20).toBe(depthLimit(Math.log2(1e-40)) - at30);
    expect(depthLimit(-1e6)).toBe(AUTO_LIMIT_CAP);
  });
});

describe('autoChoice', () => {
  it('raises a deep view until its points escape, continuing only the points still running', () => {
    // a deep view: every count between 9,000 and 18,000, far above a start of 4,000
    const truth = spread(1000, 9000, 18_000);
    const { probe, asked } = fakeProbe(truth);
    const choice = autoChoice(4000, truth.length, probe);
    expect(choice.mode).toBe('auto');
    expect(choice.iterations).toBeGreaterThanOrEqual(18_000);
    expect(atLimitShare(choice.census)).toBe(0);
    // 4000 → 8000 → 16000 → 32000: each raise probes only what the last one left running
    expect(asked.map(([limit]) => limit)).toEqual([4000, 8000, 16_000, 32_000]);
    expect(asked[0]![1]).toBe(1000);
    expect(asked[3]![1]).toBe(truth.filter((t) => t > 16_000).length);
  });

  it('stops within its share of points at the limit and does not chase the last few', () => {
    // 0.3 % of the points never escape and are not proven: under the share, so no raise at all
    const truth: number[] = [...spread(997, 10, 900), Infinity, Infinity, Infinity];
    const { probe, asked } = fakeProbe(truth);
    const choice = autoChoice(1000, truth.length, probe);
    expect(3 / 1000).toBeLessThan(AUTO_AT_LIMIT_SHARE);
    expect(asked).toHaveLength(1);
    expect(choice.iterations).toBeGreaterThanOrEqual(1000);
    expect(choice.census).toEqual({ points: 1000, proven: 0, atLimit: 3 });
  });

  it('leaves proven interior points out of the share, however many', () => {
    const truth: (number | 'proven')[] = [...Array<'proven'>(900).fill('proven'), ...spread(100, 5, 500)];
    const choice = autoChoice(1000, truth.length, fakeProbe(truth).probe);
    expect(choice.census).toMatchObject({ proven: 900, atLimit: 0 });
    expect(choice.iterations).toBe(AUTO_LIMIT_FLOOR);
  });

  it('judges a doubling by the points not proven bounded: a few slow escapers among them are not fruitless', () => {
    // 90 % proven interior; of the 100 open points, 4 escape one by one over four doublings
    const slow = [1500, 3000, 6000, 12_000];
    const truth = [...Array<'proven'>(900).fill('proven'), ...spread(96, 5, 500), ...slow];
    const choice = autoChoice(1000, truth.length, fakeProbe(truth).probe);
    expect(choice.census).toMatchObject({ proven: 900, atLimit: 0 });
    expect(choice.iterations).toBeGreaterThanOrEqual(12_000);
  });

  it('stops after a doubling that frees almost nothing: unproven interior points cost no more', () => {
    // 30 % of the view bounded but not provably so, the rest escaping early
    const truth: number[] = [...spread(700, 10, 800), ...Array<number>(300).fill(Infinity)];
    const { probe, asked } = fakeProbe(truth);
    const choice = autoChoice(1000, truth.length, probe);
    expect(asked.map(([limit]) => limit)).toEqual([1000, 2000]);
    // the limit before the fruitless doubling, half again over the highest count seen escaping
    expect(choice.iterations).toBe(1200);
    expect(choice.capped).toBe(false);
    expect(limitNotice(choice)).toBeUndefined();
  });

  it('lowers a shallow view below its depth start when its counts end far lower', () => {
    const truth = spread(1000, 3, 1500);
    const choice = autoChoice(16_000, truth.length, fakeProbe(truth).probe);
    // 16000 → 8000 → 4000 → 2000 all hold every count (1000 would leave a third at the limit), and
    // the limit stays half again over the highest count seen
    expect(choice.iterations).toBe(2250);
    expect(choice.census.atLimit).toBe(0);
  });

  it('lowers no further than the floor it is given: a fractal whose old default was lower', () => {
    const truth = spread(1000, 2, 40);
    expect(autoChoice(1000, truth.length, fakeProbe(truth).probe).iterations).toBe(1000);
    // 1000 → 500 → 250 → 125 hold every count; 63 is under the floor of 100
    const low = autoChoice(1000, truth.length, fakeProbe(truth).probe, Infinity, 100);
    expect(low.iterations).toBe(125);
    expect(low.census.atLimit).toBe(0);
    expect(depthLimit(Math.log2(3), 100)).toBe(100);
  });

  it('gives a view with no point ended a few doublings before it calls the raise fruitless', () => {
    const truth = Array<number>(1000).fill(15_000);
    expect(autoChoice(1000, truth.length, fakeProbe(truth).probe).iterations).toBe(22_500);
    // past those, two fruitless doublings make the view count as bounded: back to the limit before them
    const far = Array<number>(1000).fill(1e6);
    const { probe, asked } = fakeProbe(far);
    expect(autoChoice(1000, far.length, probe).iterations).toBe(4000);
    expect(asked.map(([limit]) => limit)).toEqual([1000, 2000, 4000, 8000, 16_000]);
  });

  it('stops at the work budget and says so', () => {
    const truth = Array<number>(1000).fill(50_000);
    const choice = autoChoice(1000, truth.length, fakeProbe(truth).probe, 1000 * 8000);
    // the next doubling would cost 1000 points × 16000 > the budget
    expect(choice.iterations).toBe(8000);
    expect(choice.capped).toBe(true);
    expect(limitNotice(choice)).toBe(
      `auto stopped raising the iteration limit at 8000 with 100.0 % of the view still at it (the most auto spends is ${AUTO_LIMIT_CAP})`,
    );
  });

  it('asks no point again once it ended: a resuming probe costs what one pass at the last limit does', () => {
    const truth = spread(1000, 20_000, 60_000);
    const { probe, work, asked } = fakeProbe(truth);
    const choice = autoChoice(5000, truth.length, probe);
    expect(atLimitShare(choice.census)).toBe(0);
    const last = asked.at(-1)![0]!;
    expect(last).toBe(80_000);
    expect(work()).toBe(truth.reduce((sum, t) => sum + Math.min(t, last), 0));
  });
});

describe('fixed limits', () => {
  it('take the census of the fixed limit and give the notice when most of the view is at it', () => {
    const deep = spread(1000, 9000, 18_000);
    const choice = fixedChoice(3000, deep.length, fakeProbe(deep).probe);
    expect(choice).toMatchObject({ mode: 'fixed', iterations: 3000, census: { atLimit: 1000 } });
    expect(limitNotice(choice)).toBe('most pixels reached the iteration limit of 3000: try auto');
    expect(describeLimit(choice)).toBe('iterations: 3000, 100.0 % at the limit');
    expect(limitReport(choice)).toEqual({ iterations: 3000, mode: 'fixed', atLimit: 1 });
  });

  it('say nothing under half the view at the limit', () => {
    const half = [...spread(500, 10, 900), ...spread(500, 2000, 5000)];
    const choice = fixedChoice(1000, half.length, fakeProbe(half).probe);
    expect(atLimitShare(choice.census)).toBe(0.5);
    expect(limitNotice(choice)).toBeUndefined();
    expect(describeLimit(choice)).toBe('iterations: 1000, 50.0 % at the limit');
  });
});
