import { describe, expect, it } from 'vitest';
import { pixelOffsetUnits } from '../../../src/core/pixelContract.ts';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { notPerturbable } from '../../../src/precision/maps/mapExpr.ts';
import { lastingMapOrbit, mapReferenceOrbit } from '../../../src/precision/maps/mapOrbit.ts';
import { compileDeltaStep, diffabs, perturbMapPoint } from '../../../src/precision/maps/mapPerturbation.ts';
import { pixelGeometry } from '../../../src/precision/pipeline/view.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { formulaCase, type FormulaCase } from '../../support/formulaCases.ts';

/**
 * Perturbation of formula maps with double deltas on the CPU (`precision/maps`), against the MPFR ground
 * truth: the reference orbit in fixed point, the delta step with the sign cases of abs, rebasing.
 */

function perturbedStats(c: FormulaCase, lasting = true) {
  const steps = formulaForm(c.formula).formula.steps;
  const pixel = Number(c.scale) / c.height;
  const req = {
    steps,
    center: c.center,
    maxiter: c.maxiter,
    bailout: c.bailout,
    // the bits the frame gives its reference (`mapFrame.ts`)
    bits: pixelGeometry({ ...c, rotation: 0 }).bits,
  };
  const orbit = lasting
    ? lastingMapOrbit(req, (c.width / 2) * pixel, (c.height / 2) * pixel)
    : mapReferenceOrbit(req);
  const deltas = steps.map(compileDeltaStep);
  return compareCounts(c.samples, (s) => {
    const [u, v] = pixelOffsetUnits(s.i, s.j, c.width, c.height, 1, 0);
    return perturbMapPoint(deltas, orbit, u * pixel, v * pixel, c.maxiter, c.bailout);
  });
}

describe('perturbation of formula maps (double deltas)', () => {
  it('diffabs is |X + d| − |X| without cancellation, across the fold too', () => {
    expect(diffabs(1, 1e-30)).toBe(1e-30);
    expect(diffabs(-1, 1e-30)).toBe(-1e-30);
    expect(diffabs(1e-30, -3e-30)).toBeCloseTo(1e-30, 45);
    expect(diffabs(-2e-30, 3e-30)).toBeCloseTo(-1e-30, 45);
    // the naive difference loses it entirely
    expect(Math.abs(1 + 1e-30) - Math.abs(1)).toBe(0);
  });

  it('the delta step keeps a tiny delta a plain difference would round away', () => {
    const ship = formulaForm('(abs(re(z)) + i*abs(im(z)))^2 + c').formula.steps[0]!;
    const out = new Float64Array(2);
    // Z = 0.5 − 0.25i, δ = 1e-30·(1 + i): the folded point moves by (1e-30, −1e-30) and δ' = 2·(0.5 + 0.25i)·that
    compileDeltaStep(ship)(0.5, -0.25, 1e-30, 1e-30, 0, 0, 0, 0, out);
    expect(out[0]).toBeCloseTo(1.5e-30, 44);
    expect(out[1]).toBeCloseTo(-0.5e-30, 44);
  });

  it('refuses division, which has no perturbation expansion here', () => {
    expect(notPerturbable(formulaForm('z^2 / (z + 1) + c').formula.steps)).toMatch(/not division/);
    expect(notPerturbable(formulaForm('(abs(re(z)) + i*abs(im(z)))^2 + c').formula.steps)).toBeUndefined();
  });

  for (const id of [
    'ship-1e-12',
    'ship-1e-40',
    'tricorn-1e-12',
    'hybrid-1e-20',
    'bench-ship-1e-30',
    'ship-1e-300',
  ]) {
    it(`matches the MPFR ground truth: ${id}`, () => {
      const stats = perturbedStats(formulaCase(id));
      expect(stats.stable, id).toBeGreaterThan(150);
      expect(stats.flips, id).toBe(0);
      expect(stats.exact, id).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1, id).toBeGreaterThanOrEqual(0.99);
    });
  }

  it('a reference that escapes early loses the bounded pixels: the lasting reference is what holds them', () => {
    const c = formulaCase('ship-1e-40');
    expect(perturbedStats(c, false).flips).toBeGreaterThan(20);
    expect(perturbedStats(c, true).flips).toBe(0);
  });
});
