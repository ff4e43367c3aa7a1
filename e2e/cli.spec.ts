import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test } from '@playwright/test';
import { parseDocument } from '../src/document/document.ts';
import { encodeShareHash } from '../src/document/shareUrl.ts';
import { pngSize } from './renderPageClient.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';

/** The command line end to end: it builds (if needed), serves, drives Chromium and prints one JSON line. */

const run = promisify(execFile);
const ROOT = resolve(import.meta.dirname, '..');
const dir = mkdtempSync(join(tmpdir(), 'chaos-cli-e2e-'));

async function cli(args: string[]): Promise<{ code: number; stdout: string; json: Record<string, unknown> }> {
  // CHAOS_OUT_DIR passes through, so the CLI uses the build these tests run against.
  const result = await run('npx', ['tsx', 'cli/render.ts', ...args], { cwd: ROOT, env: process.env }).then(
    (r) => ({ code: 0, stdout: r.stdout }),
    (error: { code: number; stdout: string }) => ({ code: error.code, stdout: error.stdout }),
  );
  const lines = result.stdout.trim().split('\n');
  expect(lines).toHaveLength(1);
  return { ...result, json: JSON.parse(lines[0]!) as Record<string, unknown> };
}

/**
 * Renders a one-keyframe document of `fractal` and `render` at `width`×`height` to a PNG and raw channels:
 * the result line and the raw file.
 */
async function renderRaw(
  name: string,
  keyframe: { fractal: object; render: object },
  width: number,
  height: number,
): Promise<{ json: Record<string, unknown>; raw: Buffer }> {
  const doc = join(dir, `${name}.json`);
  writeFileSync(doc, JSON.stringify({ keyframes: [keyframe] }));
  const raw = join(dir, 'out', `${name}.raw`);
  const out = join(dir, 'out', `${name}.png`);
  const { code, json } = await cli([
    doc,
    '--out',
    out,
    '--raw',
    raw,
    '--width',
    `${width}`,
    '--height',
    `${height}`,
  ]);
  expect(code).toBe(0);
  return { json, raw: readFileSync(raw) };
}

test.describe('command line', () => {
  test.setTimeout(180_000);

  test('renders a document file to PNG and raw data', async () => {
    const doc = join(dir, 'scene.json');
    writeFileSync(doc, JSON.stringify({ keyframes: [{ fractal: { type: 'mandelbrot', iterations: 100 } }] }));
    const out = join(dir, 'out', 'scene.png');
    const raw = join(dir, 'out', 'scene.raw');
    const { code, json } = await cli([doc, '--out', out, '--raw', raw, '--width', '120', '--height', '80']);
    expect(code).toBe(0);
    expect(json).toMatchObject({
      ok: true,
      out,
      width: 120,
      height: 80,
      backend: 'webgl2',
      precision: 'f32',
      raw,
    });
    // auto says why it drew with WebGL2 (here a software rasterizer, or WebGPU measured no faster)
    expect(json.backendReason).toMatch(/^auto: webgl2, /);
    expect(typeof json.renderMs).toBe('number');
    expect(pngSize(readFileSync(out))).toEqual({ width: 120, height: 80 });
    expect(statSync(raw).size).toBe(120 * 80 * 2 * 4);
  });

  test('reports the iteration limit and the share of the view at it, with the notice for a fixed limit', async () => {
    const render = async (name: string, iterations: number | 'auto', scale: string) => {
      const fractal = { type: 'mandelbrot', iterations };
      const render = { method: 'complexPlot', center: [...SEAHORSE], scale };
      const { json, raw } = await renderRaw(name, { fractal, render }, 96, 54);
      // the rendered pixels themselves, independently of the probe's census
      const counts = new Float32Array(raw.buffer.slice(raw.byteOffset, raw.byteOffset + raw.byteLength));
      let bounded = 0;
      for (let p = 0; p < counts.length; p += 2) if (counts[p]! < 0) bounded++;
      return { json, boundedShare: bounded / (counts.length / 2) };
    };
    const fixed = await render('fixed', 3000, '1e-13');
    expect(fixed.json.limit).toMatchObject({ iterations: 3000, mode: 'fixed' });
    expect((fixed.json.limit as { atLimit: number }).atLimit).toBeGreaterThan(0.5);
    expect(fixed.json.notices).toContain('most pixels reached the iteration limit of 3000: try auto');
    expect(fixed.boundedShare).toBeGreaterThan(0.5);

    const auto = await render('auto', 'auto', '1e-13');
    const limit = auto.json.limit as { iterations: number; mode: string; atLimit: number };
    expect(limit.mode).toBe('auto');
    expect(limit.iterations).toBeGreaterThan(3000);
    expect(limit.atLimit).toBeLessThan(0.01);
    expect(auto.json.notices).toBeUndefined();
    expect(auto.boundedShare).toBeLessThan(0.01);
  });

  test('reports a limit the frame’s own pixels raised, with their census', async () => {
    const render = async (name: string, iterations: number | 'auto') => {
      const fractal = { type: 'mandelbrot', iterations };
      // a view of the seahorse zoom whose probe under-chooses (float32 however coarse, on both sides)
      const render = { method: 'complexPlot', center: [...SEAHORSE], scale: '1e-5', precision: 'f32' };
      return renderRaw(name, { fractal, render }, 320, 180);
    };
    const auto = await render('raised', 'auto');
    const limit = auto.json.limit as {
      iterations: number;
      mode: string;
      atLimit: number;
      raisedFrom?: number;
    };
    expect(limit.mode).toBe('auto');
    expect(limit.raisedFrom).toBeGreaterThan(0);
    expect(limit.iterations).toBeGreaterThan(limit.raisedFrom!);
    // the census of the final frame's pixels: some still at its limit, which a fixed render there shares
    expect(limit.atLimit).toBeGreaterThan(0);
    const fixed = await render('raisedFixed', limit.iterations);
    expect(fixed.json.limit).toMatchObject({ iterations: limit.iterations, mode: 'fixed' });
    expect(auto.raw.equals(fixed.raw)).toBe(true);
  });

  test('renders a share URL of a line drawing to SVG', async () => {
    const parsed = parseDocument({
      settings: { width: 64, height: 40 },
      keyframes: [{ fractal: { type: 'tree' } }],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const out = join(dir, 'shared.svg');
    const { code, json } = await cli([`http://127.0.0.1:5173/${encodeShareHash(parsed.doc)}`, '--out', out]);
    expect(code).toBe(0);
    expect(json).toMatchObject({ ok: true, out, width: 64, height: 40, backend: 'canvas2d' });
    expect(readFileSync(out, 'utf8')).toMatch(/^<svg [^>]*width="64" height="40"/);
  });

  test('rejects a bad document and a bad flag with a clear message', async () => {
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, JSON.stringify({ keyframes: [{ fractal: { type: 'mandelbrot', iterations: 0 } }] }));
    const invalid = await cli([bad, '--out', join(dir, 'bad.png')]);
    expect(invalid.code).toBe(1);
    expect(invalid.json).toEqual({
      ok: false,
      error: `${bad}: keyframes[0].fractal.iterations: expected an integer ≥ 1`,
    });

    const missing = await cli([join(dir, 'nope.json'), '--out', join(dir, 'nope.png')]);
    expect(missing.code).toBe(1);
    expect(missing.json.error).toBe(`DOC: no such file ${JSON.stringify(join(dir, 'nope.json'))}`);

    const flag = await cli([bad, '--out', join(dir, 'x.png'), '--width', 'wide']);
    expect(flag.code).toBe(1);
    expect(flag.json.error).toBe('--width: expected an integer from 1 to 65536, got "wide"');
  });
});
