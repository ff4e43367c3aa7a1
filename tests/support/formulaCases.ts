import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { formulaDf64Map } from '../../src/fractals/escape/formula/df64Mirror.ts';
import { formulaForm } from '../../src/fractals/escape/formula/formula.ts';
import { df64Offset, df64Pixel, type Df64Params } from '../../src/precision/df64/arithmetic.ts';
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

/** A formula view the df64 CPU mirror is compared on, pixel by pixel. */
export interface Df64MirrorView {
  readonly formula: string;
  readonly plane: 'parameter' | 'dynamical';
  readonly center: readonly [string, string];
  readonly scale: string;
  /** the fixed c of the dynamical plane */
  readonly c: readonly [number, number];
  readonly maxiter: number;
}

/**
 * How many of a GPU df64 render's counts (`count(i, j)`) the generated program's CPU mirror gives too, and
 * how many distinct counts the mirror found (a view of one count would test nothing).
 */
export function df64MirrorAgreement(
  view: Df64MirrorView,
  width: number,
  height: number,
  count: (i: number, j: number) => number,
): { same: number; distinct: number } {
  const params: Df64Params = {
    plane: view.plane,
    power: 2,
    map: formulaDf64Map(formulaForm(view.formula)),
    maxiter: view.maxiter,
    bailout: 2,
    c: view.c,
    periodicity: true,
  };
  let same = 0;
  const counts = new Set<number>();
  for (let j = 0; j < height; j++)
    for (let i = 0; i < width; i++) {
      const cpu = df64Pixel(params, view.center, df64Offset(i, j, width, height, view.scale)).count;
      counts.add(cpu);
      if (count(i, j) === cpu) same++;
    }
  return { same, distinct: counts.size };
}
