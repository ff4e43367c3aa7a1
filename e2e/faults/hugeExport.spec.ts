import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test, type Page } from '@playwright/test';
import { readPngFile } from '../../tests/support/pngFile.ts';
import { openRenderPage } from '../renderPageClient.ts';
import { median, moveInput, startProbe, stopProbe } from '../../tests/support/faultKit.ts';

/*
 * The streaming encoder end to end, at sizes CI can afford: a 40000-pixel-wide PNG read back row by row and
 * compared with the raw pixels, a 40000×1000 one that takes several bands while the render page keeps
 * painting, and the command line writing a streamed file. Chromium's canvas stops at 16384² pixels of area,
 * which is what the old canvas-based export hit; the sizes past it (8000², 16000², 32000²) are
 * `npm run bench:faults`.
 */

const dir = mkdtempSync(join(tmpdir(), 'chaos-huge-export-'));
test.afterAll(() => rmSync(dir, { recursive: true, force: true }));

const wide = (width: number, height: number) =>
  JSON.stringify({
    settings: { width, height },
    keyframes: [
      { fractal: { type: 'mandelbrot', iterations: 200 }, render: { method: 'complexPlot', scale: '0.05' } },
    ],
  });

/** Streams `pngTo` into a file; the file's path and the sizes of the pieces the page sent. */
async function exportToFile(page: Page, doc: string, name: string) {
  const path = join(dir, name);
  const file = await open(path, 'w');
  const pieces: number[] = [];
  await page.exposeFunction(`sink_${name.replace(/\W/g, '_')}`, async (base64: string) => {
    const bytes = Buffer.from(base64, 'base64');
    pieces.push(bytes.length);
    await file.write(bytes);
  });
  const result = await page.evaluate(([d, sink]) => window.chaosRender!.pngTo(d, sink), [
    doc,
    `sink_${name.replace(/\W/g, '_')}`,
  ] as const);
  await file.close();
  if (!result.ok) throw new Error(result.error);
  return { path, pieces, result };
}

test('a 40000-wide PNG holds exactly the rendered pixels', async ({ page }) => {
  test.setTimeout(120_000);
  await openRenderPage(page);
  const [width, height] = [40_000, 16];
  const doc = wide(width, height);
  const { path, result } = await exportToFile(page, doc, 'wide.png');
  expect(result.bytes).toBeGreaterThan(1000);
  const rgba = await page.evaluate((d) => window.chaosRender!.rgba(d), doc);
  if (!rgba.ok) throw new Error(rgba.error);
  const pixels = Buffer.from(rgba.base64, 'base64');
  let mismatched = 0;
  const info = await readPngFile(path, (j, row) => {
    for (let i = 0; i < width; i++)
      for (let c = 0; c < 3; c++) if (row[3 * i + c] !== pixels[4 * (j * width + i) + c]) mismatched++;
  });
  expect([info.width, info.height, info.channels]).toEqual([width, height, 3]);
  expect(mismatched).toBe(0);
});

test('a 40000×1000 export streams in several bands and pieces, and the page paints meanwhile', async ({
  page,
}) => {
  test.setTimeout(240_000);
  await openRenderPage(page);
  await startProbe(page);
  const exported = exportToFile(page, wide(40_000, 1000), 'bands.png');
  const keys = moveInput(page, 4000);
  const { path, pieces } = await exported;
  await keys;
  const probe = await stopProbe(page);
  test.info().annotations.push({
    type: 'responsiveness',
    description: `longest frame gap ${probe.maxFrameGap.toFixed(0)} ms, input median ${median(probe.inputMs).toFixed(0)} ms`,
  });
  // a band holds at most 64 MB of RGBA (419 rows at this width): the file leaves in pieces as bands finish
  expect(pieces.length).toBeGreaterThanOrEqual(3);
  expect(Math.max(...pieces)).toBeLessThanOrEqual((4 << 20) + 12);
  const colors = new Set<number>();
  const info = await readPngFile(path, (j, row) => {
    if (j % 100 === 0)
      for (let i = 0; i < row.length; i += 3 * 97)
        colors.add((row[i]! << 16) | (row[i + 1]! << 8) | row[i + 2]!);
  });
  expect([info.width, info.height]).toEqual([40_000, 1000]);
  expect(colors.size).toBeGreaterThan(20);
  expect(probe.maxFrameGap).toBeLessThanOrEqual(1000);
});

test('the command line streams a 40000-wide PNG into its file, and a refused document writes nothing', async () => {
  test.setTimeout(180_000);
  const run = promisify(execFile);
  const cli = (args: string[]) =>
    // CHAOS_OUT_DIR passes through, so the CLI uses the build these tests run against
    run('npx', ['tsx', 'cli/render.ts', ...args], {
      cwd: resolve(import.meta.dirname, '../..'),
      env: process.env,
    }).then(
      (r) => JSON.parse(r.stdout.trim()) as Record<string, unknown>,
      (error: { stdout: string }) => JSON.parse(error.stdout.trim()) as Record<string, unknown>,
    );
  const docPath = join(dir, 'cli-doc.json');
  writeFileSync(docPath, wide(40_000, 12));
  const out = join(dir, 'cli', 'wide.png');
  expect(await cli([docPath, '--out', out])).toMatchObject({ ok: true, out, width: 40_000, height: 12 });
  const info = await readPngFile(out);
  expect([info.width, info.height]).toEqual([40_000, 12]);
  // a document the page refuses: no image and no partial file
  writeFileSync(docPath, JSON.stringify({ keyframes: [{ fractal: { type: 'mandelbrot', iterations: 0 } }] }));
  const bad = join(dir, 'cli-bad', 'bad.png');
  expect(await cli([docPath, '--out', bad])).toMatchObject({ ok: false });
  expect(existsSync(bad)).toBe(false);
  expect(readdirSync(join(dir, 'cli')).filter((name) => name.endsWith('.part'))).toEqual([]);
});
