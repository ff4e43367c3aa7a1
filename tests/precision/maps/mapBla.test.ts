import { describe, expect, it } from 'vitest';
import { pixelOffsetUnits } from '../../../src/core/pixelContract.ts';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { referenceFor, stepJacobian } from '../../../src/precision/maps/mapBla.ts';
import { stableFolds } from '../../../src/precision/maps/mapSigns.ts';
import {
  compileDeltaStep,
  perturbMapPoint,
  type DeltaStep,
} from '../../../src/precision/maps/mapPerturbation.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { caseReferences, formulaCase, type FormulaCase } from '../../support/formulaCases.ts';

/** Bilinear approximation of non-holomorphic maps (`precision/maps/mapBla.ts`) against the MPFR ground truth. */

const SHIP = '(abs(re(z)) + i*abs(im(z)))^2 + c';
const stepOf = (formula: string) => formulaForm(formula).formula.steps[0]!;

function blaStats(c: FormulaCase) {
  const { steps, pixel, refs, center } = caseReferences(c);
  let calls = 0;
  const counted: DeltaStep[] = steps.map(compileDeltaStep).map((step): DeltaStep => (...args) => {
    calls++;
    step(...args);
  });
  const run = (withBla: boolean) => {
    calls = 0;
    // the iterations of the samples that escape, and the steps they took (the rest were skipped)
    let escaping = 0;
    let escapingCalls = 0;
    const stats = compareCounts(c.samples, (s) => {
      const [u, v] = pixelOffsetUnits(s.i, s.j, c.width, c.height, 1, 0);
      const ref = withBla ? referenceFor(refs, center, u * pixel, v * pixel) : refs.main;
      const before = calls;
      const count = perturbMapPoint(
        counted,
        ref.orbit,
        u * pixel,
        v * pixel,
        c.maxiter,
        c.bailout,
        undefined,
        withBla ? ref.bla : undefined,
      );
      if (count >= 0) {
        escaping += count;
        escapingCalls += calls - before;
      }
      return count;
    });
    return { stats, calls, escapingSkipped: 1 - escapingCalls / escaping };
  };
  return { refs, plain: run(false), skipping: run(true) };
}

describe('bilinear approximation of formula maps', () => {
  it("a Burning Ship step's Jacobian is 2G times the reference's sign case, valid up to the fold", () => {
    // Z = −0.5 + 0.25i folds to G = 0.5 + 0.25i: δ' = 2G·(−δx + i·δy)
    const step = stepJacobian(stepOf(SHIP), -0.5, 0.25, [0, 0], 0)!;
    expect([...step.a]).toEqual([-1, -0.5, -0.5, 1]);
    expect([...step.b]).toEqual([1, 0, 0, 1]);
    // the nearer coordinate is 0.25 from its axis; half of it, with δc adding nothing
    expect(step.fold).toBe(0.125);
    expect(step.r).toBeCloseTo(2 ** -53 * Math.hypot(0.5, 0.25), 30);
    // δc of the image eats into the fold only where the folded coordinate depends on c
    expect(stepJacobian(stepOf(SHIP), -0.5, 0.25, [0, 0], 0.1)!.fold).toBe(0.125);
    // abs(re(z + c)): ½·(0.5 − |δc|)/1, as R₀ − β·|δc|
    const shifted = stepJacobian(stepOf('abs(re(z + c)) + c'), -0.5, 0.25, [0, 0], 0.1)!;
    expect([shifted.fold, shifted.beta]).toEqual([0.25, 0.5]);
  });

  it("Tricorn's Jacobian is a reflection times 2·conj(Z); a reference on the fold has radius 0", () => {
    const step = stepJacobian(stepOf('conj(z)^2 + c'), 0.5, 0.25, [0, 0], 0)!;
    // 2·conj(Z)·conj(δ) = (1 − 0.5i)(δx − iδy)
    expect([...step.a]).toEqual([1, -0.5, -0.5, -1]);
    expect(stepJacobian(stepOf(SHIP), 0.5, 0, [0, 0], 0)!.r).toBe(0);
  });

  it('Burning Ship folds never for Im c ≥ 0, where its imaginary part stays ≥ 0', () => {
    const folds = stableFolds(formulaForm(SHIP).formula.steps, ['any', 'pos']);
    expect([...folds[0]!.values()]).toEqual([1]);
    expect(stableFolds(formulaForm(SHIP).formula.steps, ['any', 'neg'])[0]!.size).toBe(0);
    // a hybrid's z² step loses the sign, so its Burning Ship step folds
    const hybrid = formulaForm(`z^2 + c; ${SHIP}`).formula.steps;
    expect(stableFolds(hybrid, ['any', 'pos']).every((m) => m.size === 0)).toBe(true);
  });

  it('a map multiplying δc by δ has no bilinear form', () => {
    expect(stepJacobian(stepOf('c*z^2 + c'), 0.5, 0.25, [0.1, 0], 0)).toBeUndefined();
    expect(stepJacobian(stepOf('z^2 + c*c'), 0.5, 0.25, [0.1, 0], 0)).toBeUndefined();
    // holomorphic: A is multiplication by 2Z = 1 + 0.5i, B by 2
    const j = stepJacobian(stepOf('z^2 + 2*c'), 0.5, 0.25, [0.1, 0], 0);
    expect([...(j?.a ?? [])]).toEqual([1, -0.5, 0.5, 1]);
    expect([...(j?.b ?? [])]).toEqual([2, 0, 0, 2]);
  });

  /**
   * Per case, the least share of the escaping samples' iterations that skips must take (measured a little
   * above it). Bounded samples of Burning Ship beside the real axis wander a chaotic real orbit with δ soon
   * as large as Z, where no linear step holds, so their share is nearly nothing: the escaping ones show
   * whether skips work. At 1e-12 none holds (|δc| exceeds ε·|Z|).
   */
  const cases: Record<string, number> = {
    'ship-1e-12': 0,
    'ship-1e-40': 0.55,
    'tricorn-1e-12': 0,
    'hybrid-1e-20': 0.03,
    'bench-ship-1e-30': 0.4,
    'bench-mandelbrot-1e-30': 0.4,
    'ship-1e-300': 0.9,
  };
  for (const [id, share] of Object.entries(cases)) {
    it(`skips steps and still matches the MPFR ground truth: ${id}`, () => {
      const { refs, plain, skipping } = blaStats(formulaCase(id));
      expect(refs.main.bla?.levels.length, id).toBeGreaterThan(0);
      expect(skipping.stats.stable, id).toBeGreaterThan(150);
      expect(skipping.stats.flips, id).toBe(0);
      expect(skipping.stats.exact, id).toBeGreaterThanOrEqual(0.95);
      expect(skipping.stats.within1, id).toBeGreaterThanOrEqual(0.99);
      // at 1e-12 no skip holds (|δc| exceeds ε·|Z|); deeper, a skip replaces steps
      if (share === 0) expect(skipping.calls, id).toBe(plain.calls);
      else expect(skipping.escapingSkipped, id).toBeGreaterThanOrEqual(share);
      expect(plain.escapingSkipped, id).toBe(0);
    });
  }
});
