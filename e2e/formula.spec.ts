import { execFile } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test } from '@playwright/test';
import { pixelOffsetUnits, pixelToPoint } from '../src/core/pixelContract.ts';
import { formulaForm } from '../src/fractals/escape/formula/formula.ts';
import { lastingMapOrbit } from '../src/precision/maps/mapOrbit.ts';
import { compileDeltaStep, perturbMapPoint } from '../src/precision/maps/mapPerturbation.ts';
import { FORMULA_PRESETS } from '../src/fractals/escape/formula/presets.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { fractalReference } from '../tests/support/fractalReference.ts';
import { formulaCase, formulaCaseDocument, formulaCases } from '../tests/support/formulaCases.ts';
import { referenceCases, type ReferenceCase } from '../tests/support/referenceCases.ts';
import { canvasPixels, differingFraction, MAIN, waitRendered } from './appHelpers.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * The formula fractal on the GPU: `z^2 + c` gives the built-in Mandelbrot's raw counts on every shared
 * reference view, a generated program (Burning Ship) follows its CPU reference, the panel shows a bad formula's
 * error and keeps the document, and the command line answers a bad formula with `{"ok": false, ...}`. With
 * `iterations: "auto"` a formula (and a Newton basin) renders at the limit chosen for its view, which the
 * status bar and the command line's result report.
 */

type Fractal = Record<string, unknown>;

function viewDocument(c: ReferenceCase, fractal: Fractal, width: number, height: number, precision: string) {
  return {
    settings: { width, height },
    keyframes: [
      {
        fractal,
        render: {
          method: 'complexPlot',
          center: c.center,
          scale: c.scale,
          rotation: c.rotation ?? 0,
          precision,
        },
      },
    ],
  };
}

/** The built-in fractal of a reference case and the same map written as a formula. */
function caseFractals(c: ReferenceCase): { builtIn: Fractal; formula: Fractal } {
  const common = { iterations: c.maxiter, bailout: c.bailout };
  if (c.fractal === 'mandelbrot')
    return {
      builtIn: { type: 'mandelbrot', ...common },
      formula: { type: 'formula', formula: 'z^2 + c', ...common },
    };
  const fixed = [Number(c.c![0]), Number(c.c![1])];
  return {
    builtIn: { type: 'julia', c: fixed, ...common },
    formula: { type: 'formula', formula: 'z*z + c', plane: 'dynamical', c: fixed, ...common },
  };
}

test.describe('formula renders', () => {
  test.setTimeout(240_000);
  test.beforeEach(async ({ page }) => openRenderPage(page));

  test('z^2 + c gives the built-in raw counts on every shared reference view (float32 and auto)', async ({
    page,
  }) => {
    for (const c of referenceCases()) {
      // the deep views cost many iterations per pixel in software rendering: a reduced image of the same view
      const small = c.maxiter > 5000 || Number(c.scale) < 1e-6;
      const [width, height] = small ? [96, 54] : [c.width, c.height];
      for (const precision of small ? ['f32', 'auto'] : ['f32']) {
        const { builtIn, formula } = caseFractals(c);
        const mine = await callRender(page, 'raw', viewDocument(c, formula, width, height, precision));
        const theirs = await callRender(page, 'raw', viewDocument(c, builtIn, width, height, precision));
        if (!mine.ok) throw new Error(mine.error);
        if (!theirs.ok) throw new Error(theirs.error);
        expect(mine.precision, `${c.id} ${precision}`).toBe(theirs.precision);
        const a = float32s(mine.base64);
        const b = float32s(theirs.base64);
        let differ = 0;
        for (let k = 0; k < a.length; k += 2) if (a[k] !== b[k]) differ++;
        expect(differ, `${c.id} ${precision} (${mine.precision})`).toBe(0);
        // and the counts are real counts, where the mode resolves the view (float32 calls the cusp all bounded)
        if (precision === 'auto' || !small)
          expect(
            a.some((v, k) => k % 2 === 0 && v > 0),
            c.id,
          ).toBe(true);
      }
    }
  });

  test('auto against the MPFR ground truth: Burning Ship, Tricorn and a hybrid', async ({ page }) => {
    // the deep views are perturbed on the CPU, checked against the same truth in the unit tests
    for (const c of formulaCases().filter((k) => k.id.endsWith('-full'))) {
      const result = await callRender(page, 'raw', formulaCaseDocument(c));
      if (!result.ok) throw new Error(result.error);
      const gpu = float32s(result.base64);
      const stats = compareCounts(c.samples, (s) => gpu[2 * (s.j * c.width + s.i)]!);
      test.info().annotations.push({
        type: c.id,
        description: `${result.precision}: exact ${stats.exact.toFixed(3)}, within one ${stats.within1.toFixed(3)}, flips ${stats.flips}`,
      });
      expect(result.precision, c.id).toBe('f32');
      expect(stats.flips, c.id).toBe(0);
      expect(stats.exact, c.id).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1, c.id).toBeGreaterThanOrEqual(0.99);
    }
  });

  test('auto perturbs Burning Ship past float32 with the map kernel: same counts as in Node', async ({
    page,
  }) => {
    const c = formulaCase('ship-1e-12');
    const [width, height, maxiter] = [96, 54, 1000];
    const result = await callRender(
      page,
      'raw',
      formulaCaseDocument({ ...c, maxiter }, 'auto', { width, height }),
    );
    if (!result.ok) throw new Error(result.error);
    expect(result.precision).toBe('perturbation-f64');
    const gpu = float32s(result.base64);
    const steps = formulaForm(c.formula).formula.steps;
    const pixel = Number(c.scale) / height;
    const orbit = lastingMapOrbit(
      { steps, center: c.center, maxiter, bailout: c.bailout, bits: Math.ceil(-Math.log2(pixel)) + 64 },
      (width / 2) * pixel,
      (height / 2) * pixel,
    );
    const deltas = steps.map(compileDeltaStep);
    let same = 0;
    const counts = new Set<number>();
    for (let j = 0; j < height; j++)
      for (let i = 0; i < width; i++) {
        const [u, v] = pixelOffsetUnits(i, j, width, height, 1, 0);
        const count = perturbMapPoint(deltas, orbit, u * pixel, v * pixel, maxiter, c.bailout);
        counts.add(count);
        if (gpu[2 * (j * width + i)] === count) same++;
      }
    expect(same).toBe(width * height);
    expect(counts.size).toBeGreaterThan(10);
  });

  test('a generated program (Burning Ship, Tricorn, a hybrid) follows its CPU reference', async ({
    page,
  }) => {
    const [width, height] = [160, 96];
    const center: [number, number] = [-0.45, -0.5];
    const scale = 3.2;
    for (const text of [
      FORMULA_PRESETS.burningShip!,
      FORMULA_PRESETS.tricorn!,
      FORMULA_PRESETS.mandelbrotBurningShip!,
    ]) {
      const fractal = { type: 'formula', formula: text, iterations: 200 };
      const doc = {
        settings: { width, height },
        keyframes: [
          {
            fractal,
            render: {
              method: 'complexPlot',
              center: center.map(String),
              scale: String(scale),
              precision: 'f32',
            },
          },
        ],
      };
      const result = await callRender(page, 'raw', doc);
      if (!result.ok) throw new Error(result.error);
      const gpu = float32s(result.base64);
      const at = fractalReference(fractal);
      let same = 0;
      let flipped = 0;
      for (let j = 0; j < height; j++)
        for (let i = 0; i < width; i++) {
          const cpu = at(...pixelToPoint(i, j, width, height, center, scale, 0)).count;
          if (gpu[2 * (j * width + i)] === cpu) same++;
          if (gpu[2 * ((height - 1 - j) * width + i)] === cpu) flipped++;
        }
      const agreed = same / (width * height);
      test.info().annotations.push({ type: text, description: agreed.toFixed(4) });
      expect(agreed, text).toBeGreaterThanOrEqual(0.98);
      // the view is off the real axis: an upside-down image would not agree
      expect(flipped / (width * height), text).toBeLessThan(0.9);
    }
  });
});

test("the panel shows a bad formula's error as it is typed and keeps the document; presets fill the field", async ({
  page,
}) => {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate(() =>
    window.chaos!.setDocument({
      keyframes: [{ fractal: { type: 'formula', formula: 'z^2 + c', iterations: 100 } }],
    }),
  );
  await waitRendered(page);
  const field = page.locator('#fractal-formula');
  await expect(field).toHaveValue('z^2 + c');
  await field.fill('z^2 +) c');
  await expect(page.locator('[data-field="formula"] .field-error')).toContainText(
    'formula: unexpected ")" at column 6',
  );
  const kept = await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal);
  expect(kept).toMatchObject({ type: 'formula', formula: 'z^2 + c' });
  await field.fill('conj(z)^2 + c');
  await expect(page.locator('[data-field="formula"] .field-error')).toHaveText('');
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal))
    .toMatchObject({ formula: 'conj(z)^2 + c' });
  await page.locator('select[data-picker="preset"]').selectOption('burningShip');
  await expect(field).toHaveValue(FORMULA_PRESETS.burningShip!);
  await waitRendered(page);
  // past float32, a formula perturbation cannot take (division) says so in the status bar
  await page.evaluate(() => {
    const doc = window.chaos!.getDocument();
    doc.keyframes[0]!.fractal = { ...doc.keyframes[0]!.fractal, formula: 'z^2 / (z + 1) + c' };
    doc.keyframes[0]!.render = { ...doc.keyframes[0]!.render, center: ['-1.7', '0.01'], scale: '1e-12' };
    window.chaos!.setDocument(doc);
  });
  await waitRendered(page);
  await expect(page.locator('[data-field="notices"]')).toContainText('this formula cannot be perturbed');
});

test('the command line answers a bad formula with ok: false and the position', async () => {
  test.setTimeout(120_000);
  const dir = mkdtempSync(join(tmpdir(), 'chaos-formula-'));
  const doc = join(dir, 'bad.json');
  writeFileSync(doc, JSON.stringify({ keyframes: [{ fractal: { type: 'formula', formula: 'z^2 + c)' } }] }));
  const result = await promisify(execFile)(
    'npx',
    ['tsx', 'cli/render.ts', doc, '--out', join(dir, 'bad.png')],
    {
      cwd: resolve(import.meta.dirname, '..'),
      env: process.env,
    },
  ).then(
    (r) => ({ code: 0, stdout: r.stdout }),
    (error: { code: number; stdout: string }) => ({ code: error.code, stdout: error.stdout }),
  );
  expect(result.code).toBe(1);
  expect(JSON.parse(result.stdout.trim())).toEqual({
    ok: false,
    error: `${doc}: keyframes[0].fractal.formula: unexpected ")" at column 8`,
  });
});

test('a formula keyframe with auto renders at the limit chosen for its view; Newton shows the same control', async ({
  page,
}) => {
  test.setTimeout(180_000);
  await page.goto('/');
  await waitRendered(page);
  const keyframe = {
    fractal: { type: 'formula', formula: FORMULA_PRESETS.burningShip },
    render: { method: 'complexPlot', center: ['-0.45', '-0.5'], scale: '2.8' },
  };
  await page.evaluate((k) => window.chaos!.setDocument({ keyframes: [k] }), keyframe);
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations)).toBe(
    'auto',
  );
  await expect(page.locator('#fractal-iterations-auto')).toBeChecked();
  const limit = page.locator('.status-bar [data-field="limit"]');
  await expect(limit).toHaveText(/^iterations: \d+ \(auto\), /);
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'done');
  const chosen = Number(/^iterations: (\d+)/.exec((await limit.textContent()) ?? '')?.[1]);
  // the rendered image is the Burning Ship, not a blank frame: many colors
  const image = await canvasPixels(page);
  const colors = new Set<number>();
  for (let k = 0; k < image.data.length; k += 4 * 97)
    colors.add((image.data[k]! << 16) | (image.data[k + 1]! << 8) | image.data[k + 2]!);
  expect(colors.size).toBeGreaterThan(20);
  // the number shown is the limit drawn: typed in as a fixed limit, it gives the same image, without "(auto)"
  const field = page.locator('#fractal-iterations');
  await field.fill(String(chosen));
  await field.press('Enter');
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations))
    .toBe(chosen);
  await waitRendered(page);
  await expect(page.locator('#fractal-iterations-auto')).not.toBeChecked();
  await expect(limit).toHaveText(new RegExp(`^iterations: ${chosen}, `));
  expect(differingFraction(image, await canvasPixels(page), 0)).toBe(0);
  // and a fixed limit far below it draws another image
  await field.fill('20');
  await field.press('Enter');
  await waitRendered(page);
  await expect(limit).toHaveText(/^iterations: 20, /);
  expect(differingFraction(image, await canvasPixels(page))).toBeGreaterThan(0.02);

  await page.evaluate(() => window.chaos!.setDocument({ keyframes: [{ fractal: { type: 'newton' } }] }));
  await waitRendered(page);
  await expect(page.locator('#fractal-iterations-auto')).toBeChecked();
  await expect(limit).toHaveText(/^iterations: \d+ \(auto\), 0 % at the limit$/);
});

test('the command line reports the limit of formula and Newton views, auto and fixed', async () => {
  test.setTimeout(240_000);
  const dir = mkdtempSync(join(tmpdir(), 'chaos-formula-limit-'));
  const render = async (name: string, fractal: Record<string, unknown>, center: string[], scale: string) => {
    const doc = join(dir, `${name}.json`);
    writeFileSync(
      doc,
      JSON.stringify({ keyframes: [{ fractal, render: { method: 'complexPlot', center, scale } }] }),
    );
    const { stdout } = await promisify(execFile)(
      'npx',
      ['tsx', 'cli/render.ts', doc, '--out', join(dir, `${name}.png`), '--width', '96', '--height', '54'],
      { cwd: resolve(import.meta.dirname, '..'), env: process.env },
    );
    return JSON.parse(stdout.trim()) as {
      ok: boolean;
      precision: string;
      limit?: unknown;
      notices?: string[];
    };
  };
  // a deep Burning Ship: its limit is probed by the map perturbation
  const c = formulaCase('ship-1e-12');
  const ship = await render('ship', { type: 'formula', formula: c.formula }, [...c.center], c.scale);
  expect(ship).toMatchObject({ ok: true, precision: 'perturbation-f64', limit: { mode: 'auto' } });
  const shipLimit = ship.limit as { iterations: number; atLimit: number };
  // its escaping pixels reach counts of about 200 (the reference samples); a fifth of the view is bounded
  expect(shipLimit.iterations).toBeGreaterThan(1000);
  expect(shipLimit.atLimit).toBeLessThan(0.5);
  // a slowly converging Newton basin: a fixed limit that leaves it at the limit gets the notice
  const slow = { type: 'newton', relaxation: [0.01, 0] };
  const fixed = await render('newton-fixed', { ...slow, iterations: 300 }, ['0.1', '0.2'], '3');
  expect(fixed.limit).toMatchObject({ mode: 'fixed', iterations: 300 });
  expect(fixed.notices).toContain('most pixels reached the iteration limit of 300: try auto');
  const auto = await render('newton-auto', slow, ['0.1', '0.2'], '3');
  expect(auto.limit).toMatchObject({ mode: 'auto' });
  expect((auto.limit as { iterations: number }).iterations).toBeGreaterThan(1000);
  expect((auto.limit as { atLimit: number }).atLimit).toBeLessThan(0.01);
  expect(auto.notices).toBeUndefined();
});
