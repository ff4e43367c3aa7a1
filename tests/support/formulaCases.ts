import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { formulaForm } from '../../src/fractals/escape/formula/formula.ts';
import { mapReferences } from '../../src/precision/maps/mapBla.ts';
import { pixelGeometry } from '../../src/precision/pipeline/view.ts';
import type { ReferenceSample } from './referenceCases.ts';

/**
 * Ground truth of the formula fractal (`tests/fixtures/formula-reference.json`, made by
 * `scripts/formula-reference.ts` in MPFR): views of Burning Ship, Tricorn and a hybrid in the shared
 * reference's format, each naming the formula a document writes for its map.
 */
export interface FormulaCase {
  readonly id: string;
  readonly fractal: 'formula';
  readonly formula: string;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly width: number;
  readonly height: number;
  readonly maxiter: number;
  readonly bailout: number;
  readonly samples: readonly ReferenceSample[];
}

const PATH = resolve(import.meta.dirname, '../fixtures/formula-reference.json');
let cached: FormulaCase[] | undefined;

export function formulaCases(): FormulaCase[] {
  cached ??= JSON.parse(readFileSync(PATH, 'utf8')) as FormulaCase[];
  return cached;
}

export function formulaCase(id: string): FormulaCase {
  const found = formulaCases().find((c) => c.id === id);
  if (!found) throw new Error(`formula case ${id} not in ${PATH}`);
  return found;
}

/** The document of a formula case at its size (or another), in the given precision mode. */
export function formulaCaseDocument(
  c: FormulaCase,
  precision = 'auto',
  size = { width: c.width, height: c.height },
) {
  return {
    settings: size,
    keyframes: [
      {
        fractal: { type: 'formula', formula: c.formula, iterations: c.maxiter, bailout: c.bailout },
        render: { method: 'complexPlot', center: c.center, scale: c.scale, precision },
      },
    ],
  };
}

/**
 * A formula case's map as the deep pipeline perturbs it at the case's own size: its steps, the pixel's side,
 * the center as doubles, and the reference orbits with their BLA tables (`mapReferences`).
 */
export function caseReferences(c: FormulaCase) {
  const steps = formulaForm(c.formula).formula.steps;
  const pixel = Number(c.scale) / c.height;
  const refs = mapReferences(
    {
      steps,
      center: c.center,
      maxiter: c.maxiter,
      bailout: c.bailout,
      bits: pixelGeometry({ ...c, rotation: 0 }).bits,
    },
    (c.width / 2) * pixel,
    (c.height / 2) * pixel,
  );
  const center = [Number(c.center[0]), Number(c.center[1])] as const;
  return { steps, pixel, refs, center };
}
