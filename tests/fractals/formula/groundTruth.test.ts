import { describe, expect, it } from 'vitest';
import { pixelToPoint } from '../../../src/core/pixelContract.ts';
import { parseDocument } from '../../../src/document/document.ts';
import { keyframeScene } from '../../../src/scene/sceneSpec.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { fractalReference } from '../../support/fractalReference.ts';
import { formulaCaseDocument, formulaCases, type FormulaCase } from '../../support/formulaCases.ts';

/** The formula's double-precision CPU reference at a case's samples, against the MPFR ground truth. */
function cpuStats(c: FormulaCase) {
  const params: { type: string; [field: string]: unknown } = {
    type: 'formula',
    formula: c.formula,
    iterations: c.maxiter,
    bailout: c.bailout,
  };
  const at = fractalReference(params);
  const center = [Number(c.center[0]), Number(c.center[1])] as const;
  return compareCounts(
    c.samples,
    (s) => at(...pixelToPoint(s.i, s.j, c.width, c.height, center, Number(c.scale), 0)).count,
  );
}

function sceneOf(c: FormulaCase) {
  const parsed = parseDocument(formulaCaseDocument(c));
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width: c.width, height: c.height });
}

describe('formula ground truth (MPFR)', () => {
  it('float32 is reported inadequate at every deep view', () => {
    for (const c of formulaCases().filter((k) => !k.id.endsWith('-full'))) {
      const parsed = parseDocument(formulaCaseDocument(c, 'f32'));
      if (!parsed.ok) throw new Error(parsed.errors.join('; '));
      const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: c.width, height: c.height });
      expect(spec.precision, c.id).toBe('f32');
      expect(spec.notices.join(' '), c.id).toMatch(/^float32 is inadequate here/);
    }
  });

  it('holds every case, with structure in each', () => {
    expect(formulaCases().map((c) => c.id)).toEqual([
      'ship-full',
      'ship-1e-12',
      'tricorn-full',
      'tricorn-1e-4',
      'ship-1e-40',
      'tricorn-1e-12',
      'hybrid-1e-20',
      'bench-ship-1e-30',
      'bench-mandelbrot-1e-30',
      'hybrid-full',
      'ship-1e-300',
    ]);
    for (const c of formulaCases()) {
      const stable = c.samples.filter((s) => s.stable);
      expect(stable.length, c.id).toBeGreaterThan(100);
      expect(new Set(stable.map((s) => s.count)).size, c.id).toBeGreaterThan(5);
    }
  });

  for (const id of ['ship-full', 'tricorn-full', 'tricorn-1e-4', 'hybrid-full']) {
    it(`the CPU reference matches it where double precision resolves the view: ${id}`, () => {
      const c = formulaCases().find((k) => k.id === id)!;
      const stats = cpuStats(c);
      expect(stats.flips, id).toBe(0);
      expect(stats.exact, id).toBeGreaterThanOrEqual(0.99);
    });
  }

  it('a wrong map fails the comparison (the check can tell Burning Ship from Tricorn)', () => {
    const ship = formulaCases().find((k) => k.id === 'ship-full')!;
    const swapped = cpuStats({ ...ship, formula: 'conj(z)^2 + c' });
    expect(swapped.exact).toBeLessThan(0.9);
  });

  it('auto renders the full views in float32, df64 where it resolves the view, and the deeper ones by deltas', () => {
    for (const c of formulaCases()) {
      const spec = sceneOf(c);
      // z^2 + c is the built-in map, whose deltas auto runs on the GPU
      const deep = c.formula === 'z^2 + c' ? 'perturbation' : 'perturbation-f64';
      // the GPU is taken as hardware until a renderer reports one: df64 reaches 1e-4, not 1e-12
      const expected = c.id.endsWith('-full') ? 'f32' : c.id === 'tricorn-1e-4' ? 'df64' : deep;
      expect(spec.precision, c.id).toBe(expected);
      if (c.id.endsWith('-full')) expect(spec.notices, c.id).toEqual([]);
    }
  });

  it("past the maps' floor auto says how deep a formula perturbs instead of failing the render", () => {
    const ship = formulaCases().find((k) => k.id === 'ship-1e-300')!;
    // a pixel of 1e-300 / 36000 ≈ 2.8e-305 lies below 2^-1010 ≈ 9.1e-305
    const spec = sceneOf({ ...ship, height: 36_000, width: 64_000 });
    expect(spec.precision).toBe('f32');
    expect(spec.notices).toEqual([
      'float32 is inadequate here: a pixel spans 1e-298 float32 steps (needs ≥ 16), so counts are wrong; ' +
        "perturbation of this map reaches pixels of about 1e-304, and this view's are 1e-305: zoom out",
    ]);
    // the built-in Mandelbrot's deltas go on, with an extended exponent
    expect(sceneOf({ ...ship, formula: 'z^2 + c', height: 36_000, width: 64_000 }).precision).toBe(
      'perturbation',
    );
  });
});
