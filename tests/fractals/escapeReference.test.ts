import { describe, expect, it } from 'vitest';
import { escapeLoop, iterateEscape } from '../../src/fractals/escape/escapeLoop.ts';
import { cpowi } from '../../src/fractals/escape/complex.ts';
import { caseReference, referenceCase } from '../support/referenceCases.ts';

describe.each(['pub-full', 'pub-julia'])('CPU reference against %s', (id) => {
  const ref = referenceCase(id);
  it('matches every stable sample exactly', () => {
    const count = caseReference(ref);
    const stable = ref.samples.filter((s) => s.stable);
    expect(stable.length).toBeGreaterThan(150);
    const wrong = stable.map((s) => ({ ...s, got: count(s.i, s.j) })).filter((s) => s.got !== s.count);
    expect(wrong).toEqual([]);
  });
});

describe('the escape loop of z²', () => {
  // written out in the loop; the same map through the power callback (routed there by another exponent,
  // which only the smooth count reads) must take the same doubles step by step
  const loop = escapeLoop({ iterations: 3000, bailout: 2, power: 2, periodicity: true }, true, (x, y) =>
    cpowi(x, y, 2),
  );
  const viaCallback = { ...loop, exponent: 3 };
  const points: [number, number][] = [];
  for (let j = 0; j < 48; j++)
    for (let i = 0; i < 64; i++) points.push([-2.1 + (2.7 * i) / 63, -1.2 + (2.4 * j) / 47]);
  // stiff: the seahorse valley, the cusp, a period-3 bulb's edge, the tip of the antenna
  points.push(
    [-0.7436438870371587, 0.13182590420531198],
    [0.25, 0],
    [-0.1225611668766536, 0.7448617666197442],
    [-2, 0],
  );

  it('gives the counts, cycles and traps of the map itself', () => {
    const differ = points.filter(([cx, cy]) => {
      const a = iterateEscape(loop, 0, 0, cx, cy, Infinity);
      const b = iterateEscape(viaCallback, 0, 0, cx, cy, Infinity);
      return a.count !== b.count || a.cls !== b.cls || a.proven !== b.proven || a.trap !== b.trap;
    });
    expect(differ).toEqual([]);
    // the grid holds escaping points, cycles proven bounded and points left at the limit
    const ends = points.map(([cx, cy]) => iterateEscape(loop, 0, 0, cx, cy, Infinity));
    expect(ends.filter((e) => e.count > 0).length).toBeGreaterThan(1000);
    expect(ends.filter((e) => e.proven).length).toBeGreaterThan(100);
  });
});
