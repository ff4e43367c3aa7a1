import { describe, expect, it } from 'vitest';
import { AUTO_LIMIT_CAP, type IterationChoice } from '../../src/scene/iterationLimit.ts';
import { limitRaiser, raisedLimit, RAISE_SHARE } from '../../src/scene/limitRaise.ts';
import type { SceneSpec } from '../../src/scene/sceneSpec.ts';

const probe = (iterations: number, atLimit = 0, mode: 'auto' | 'fixed' = 'auto'): IterationChoice => ({
  mode,
  iterations,
  census: { points: 1000, proven: 0, atLimit },
  capped: false,
});
const image = (atLimit: number, proven = 0) => ({ points: 100_000, proven, atLimit });

describe('raising a limit from the frame’s own pixels', () => {
  it('doubles an auto limit while more pixels than the probe accepted reach it', () => {
    expect(raisedLimit(probe(2000), image(2300))).toBe(4000);
    // at most the allowed share beyond the probe's own: done
    expect(raisedLimit(probe(2000), image(Math.floor(RAISE_SHARE * 100_000)))).toBeUndefined();
    // the probe judged 10 % interior: the frame may leave that much, and the allowed share beyond it
    expect(raisedLimit(probe(2000, 100), image(10_400))).toBeUndefined();
    expect(raisedLimit(probe(2000, 100), image(11_000))).toBe(4000);
  });

  it('counts only pixels not proven bounded', () => {
    // 50,000 pixels proven interior: 200 of the other 50,000 at the limit is 0.4 %
    expect(raisedLimit(probe(2000), image(200, 50_000))).toBeUndefined();
    expect(raisedLimit(probe(2000), image(1000, 50_000))).toBe(4000);
  });

  it('never raises a view the probe proved bounded throughout', () => {
    const inside = { ...probe(2000), census: { points: 1000, proven: 1000, atLimit: 0 } };
    // a frame that proves nothing (perturbation) leaves every pixel at the limit there
    expect(raisedLimit(inside, image(100_000))).toBeUndefined();
    const most = { ...probe(2000), census: { points: 1000, proven: 999, atLimit: 0 } };
    expect(raisedLimit(most, image(100_000))).toBe(4000);
  });

  it('accepts the points the probe proved bounded at the limit of a frame that proves nothing', () => {
    // the probe proved 70 % and left 3 % at the limit: 73 % did not escape, ± 1.4 % on its 1000 points
    const deep = { ...probe(50_000), census: { points: 1000, proven: 700, atLimit: 30 } };
    const perturbed = (atLimit: number) => ({ ...image(atLimit), provesNone: true as const });
    expect(raisedLimit(deep, perturbed(75_600))).toBeUndefined();
    // 4 % of the view more than that at the limit: filaments past the probe's choice
    expect(raisedLimit(deep, perturbed(77_000))).toBe(100_000);
    // a frame whose census does not tell proven pixels apart, without saying it proves none, is held to
    // the probe's share of the open points (10 %)
    expect(raisedLimit(deep, image(73_400))).toBe(100_000);
    expect(raisedLimit(deep, image(3_100, 70_000))).toBeUndefined();
    expect(raisedLimit(deep, image(3_400, 70_000))).toBe(100_000);
  });

  it('doubles a few times while nothing has escaped, even when the doublings let nothing escape', () => {
    expect(raisedLimit(probe(4000), image(100_000), image(100_000), 1)).toBe(8000);
    expect(raisedLimit(probe(4000), image(100_000), image(100_000), 4)).toBeUndefined();
  });

  it('never raises a fixed limit, nor past the cap, nor after a fruitless raise', () => {
    expect(raisedLimit(probe(2000, 0, 'fixed'), image(90_000))).toBeUndefined();
    expect(raisedLimit(probe(AUTO_LIMIT_CAP), image(90_000))).toBeUndefined();
    expect(raisedLimit(probe(AUTO_LIMIT_CAP / 2 + 1), image(90_000))).toBe(AUTO_LIMIT_CAP);
    // the last doubling let 0.1 % of the view escape: what runs behaves as interior
    expect(raisedLimit(probe(4000), image(29_900), image(30_000))).toBeUndefined();
    expect(raisedLimit(probe(4000), image(25_000), image(30_000))).toBe(8000);
  });

  it('rebuilds the spec at each raise and keeps the probe’s census as the accepted share', () => {
    const rebuilt: IterationChoice[] = [];
    const spec = (limit: IterationChoice) => ({ limit }) as unknown as SceneSpec;
    const raise = limitRaiser((limit) => {
      rebuilt.push(limit);
      return spec(limit);
    });
    const first = raise(image(20_000), spec(probe(1000, 100)));
    expect(first?.limit?.iterations).toBe(2000);
    const second = raise(image(15_000), first!);
    expect(second?.limit?.iterations).toBe(4000);
    // 14,950 → fewer than 0.2 % of the view escaped by the last doubling
    expect(raise(image(14_950), second!)).toBeUndefined();
    expect(rebuilt.map((c) => [c.iterations, c.census.atLimit])).toEqual([
      [2000, 100],
      [4000, 100],
    ]);
  });
});
