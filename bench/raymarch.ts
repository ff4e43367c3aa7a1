/**
 * Ray-march benchmark (issue 4): a power-8 Mandelbulb at 640×480 with simple lighting (one light; no shadows,
 * occlusion, fog or anti-aliasing), the app (render.html in Chromium) against Mandelbulber2's command line at
 * the same resolution, iterations, bailout, camera and detail, in one run. Writes bench/results.md's
 * `raymarch` section. Needs `mandelbulber2` on the PATH (Debian package).
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, withRenderPage } from '../cli/app.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

const WIDTH = 640;
const HEIGHT = 480;
const ITERATIONS = 10;
const BAILOUT = 2;
const REPEATS = 5;
// Mandelbulber2's default view: camera (3, −6, 2) looking at the origin, z up, "fov" 1 = a vertical field
// of view of 2·atan(1/2).
const FOV = (2 * Math.atan(0.5) * 180) / Math.PI;

const document = {
  settings: { width: WIDTH, height: HEIGHT },
  keyframes: [
    {
      fractal: { type: 'mandelbulb', power: 8, iterations: ITERATIONS, bailout: BAILOUT },
      render: {
        method: 'rayMarch',
        camera: { position: [3, -6, 2], target: [0, 0, 0], up: [0, 0, 1], fov: FOV },
        detail: 1,
        samples: 1,
      },
      shader: {
        type: 'surface',
        ambientOcclusion: 0,
        shadows: false,
        fog: 0,
        lights: [{ direction: [0.5, 0.8, 0.6] }],
      },
    },
  ],
};

async function app(): Promise<{ renderMs: number[]; renderer: string }> {
  return withRenderPage(
    async (page) => {
      const renderer = await page.evaluate(() => {
        const gl = new OffscreenCanvas(1, 1).getContext('webgl2');
        const ext = gl?.getExtension('WEBGL_debug_renderer_info');
        return ext ? String(gl!.getParameter(ext.UNMASKED_RENDERER_WEBGL)) : 'unknown';
      });
      const renderMs: number[] = [];
      // The first render compiles the program; it is the warm-up.
      for (let k = 0; k <= REPEATS; k++) {
        const result = await page.evaluate(
          (text) => window.chaosRender!.rgba(text),
          JSON.stringify(document),
        );
        if (!result.ok) throw new Error(result.error);
        if (k > 0) renderMs.push(result.renderMs);
        else {
          const png = await page.evaluate((text) => window.chaosRender!.png(text), JSON.stringify(document));
          if (png.ok) writeFileSync(join(workDir, 'app.png'), Buffer.from(png.base64, 'base64'));
        }
      }
      return { renderMs, renderer };
    },
    join(ROOT, 'dist-bench-raymarch'),
  );
}

const workDir = mkdtempSync(join(tmpdir(), 'chaos-raymarch-'));

function mandelbulber(): { wallMs: number[]; version: string } {
  const settings = join(workDir, 'bulb.fract');
  writeFileSync(
    settings,
    '# Mandelbulber settings file\n# version 2.20\n# only modified parameters\n[main_parameters]\n',
  );
  const overrides = [
    `image_width=${WIDTH}`,
    `image_height=${HEIGHT}`,
    'formula_1=2',
    'power=8',
    `N=${ITERATIONS}`,
    `bailout=${BAILOUT}`,
    'detail_level=1',
    'shadows_enabled=0',
    'ambient_occlusion_enabled=0',
    'glow_enabled=0',
    'antialiasing_enabled=0',
    'DOF_enabled=0',
  ].join('#');
  const version = execFileSync('mandelbulber2', ['--version'], {
    env: { ...process.env, QT_QPA_PLATFORM: 'offscreen' },
  })
    .toString()
    .trim()
    .split('\n')
    .pop()!;
  const wallMs: number[] = [];
  for (let k = 0; k < REPEATS; k++) {
    const start = performance.now();
    const run = spawnSync(
      'mandelbulber2',
      ['-n', '-f', 'png', '-o', join(workDir, 'mandelbulber2.png'), '-O', overrides, settings],
      {
        env: { ...process.env, QT_QPA_PLATFORM: 'offscreen' },
      },
    );
    if (run.status !== 0) throw new Error(`mandelbulber2 failed: ${run.stderr.toString()}`);
    wallMs.push(performance.now() - start);
  }
  return { wallMs, version };
}

const ours = await app();
const theirs = mandelbulber();
const a = median(ours.renderMs);
const b = median(theirs.wallMs);
const section = `## Ray march: power-8 Mandelbulb, ${WIDTH}×${HEIGHT}, simple lighting (issue 4)

Run ${new Date().toISOString()}, app renderer: ${ours.renderer}; ${theirs.version}. ${ITERATIONS} iterations, bailout ${BAILOUT}, detail 1, camera (3, −6, 2) → origin, no shadows, occlusion, fog, glow or anti-aliasing. Median of ${REPEATS} after a warm-up.

| renderer | median | all runs |
|---|---|---|
| app (render.html, render + readback) | ${a.toFixed(0)} ms | ${ours.renderMs.map((x) => x.toFixed(0)).join(', ')} |
| Mandelbulber2 CLI (whole process) | ${b.toFixed(0)} ms | ${theirs.wallMs.map((x) => x.toFixed(0)).join(', ')} |

Ratio Mandelbulber2 / app: ${(b / a).toFixed(2)}× (target ≥ 3×, app ≤ 800 ms). Images of this run: ${workDir}.`;
writeSection('bench/results.md', 'raymarch', section);
console.log(section);
