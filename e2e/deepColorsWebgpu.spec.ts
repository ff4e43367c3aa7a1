import { expect, test, type Page } from '@playwright/test';
import { parseDocument } from '../src/document/document.ts';
import { colorings } from '../src/registry/registry.ts';
import { callRender, float32s, openRenderPage, SEAHORSE } from './renderPageClient.ts';

/**
 * Deep views' colors on WebGPU against WebGL2: every escape coloring over a perturbation view, both with the
 * CPU's double deltas (the same channels, colored by each backend's color pass) and with forced GPU
 * perturbation (each backend's float32 delta passes, then its color pass). Colors within 2/255 on ≥ 99.9 %
 * of the pixels, as for the float32 views (`webgpu.spec.ts`).
 */
const WIDTH = 96;
const HEIGHT = 64;

const escapeColorings = colorings.all().filter((c) => c.appliesTo.includes('escape') && c.shader);

function doc(coloring: string, precision: 'auto' | 'perturbation') {
  return {
    settings: { width: WIDTH, height: HEIGHT },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 5000 },
        render: { method: 'complexPlot', center: [...SEAHORSE], scale: '1e-12', precision },
        shader: { type: coloring },
      },
    ],
  };
}

async function deepRgba(page: Page, d: unknown, backend: 'webgpu' | 'webgl2') {
  const out = await callRender(page, 'rgba', d, { backend });
  if (!out.ok) throw new Error(out.error);
  expect(out.backend).toBe(backend);
  expect(out.precision).toMatch(/^perturbation/);
  return { rgba: new Uint8Array(Buffer.from(out.base64, 'base64')), precision: out.precision };
}

function distinctColors(rgba: Uint8Array): number {
  const colors = new Set<number>();
  for (let p = 0; p < rgba.length; p += 4) colors.add(rgba[p]! * 65536 + rgba[p + 1]! * 256 + rgba[p + 2]!);
  return colors.size;
}

/** The share of pixels whose channels all lie within `tolerance` of the other image's, and the worst. */
function within(a: Uint8Array, b: Uint8Array, tolerance: number) {
  let close = 0;
  let worst = 0;
  for (let p = 0; p < a.length; p += 4) {
    let d = 0;
    for (let c = 0; c < 4; c++) d = Math.max(d, Math.abs(a[p + c]! - b[p + c]!));
    if (d <= tolerance) close++;
    worst = Math.max(worst, d);
  }
  return { share: close / (a.length / 4), worst };
}

test.describe('deep views’ colors on WebGPU equal WebGL2’s within 2/255', () => {
  test.setTimeout(600_000);
  let page: Page;
  test.beforeAll(async ({ browser }) => {
    page = await browser.newPage();
    await openRenderPage(page);
  });
  test.afterAll(async () => page.close());

  test('the list covers the escape colorings', () => {
    expect(escapeColorings.length).toBeGreaterThanOrEqual(8);
  });

  for (const precision of ['auto', 'perturbation'] as const) {
    test(`every escape coloring, ${precision === 'auto' ? 'double deltas' : 'GPU perturbation'}`, async () => {
      // by backend, then coloring: the deep pipeline keeps one backend's last channels for the recolorings
      const names = escapeColorings.map((c) => c.id).filter((id) => parseDocument(doc(id, precision)).ok);
      const drawn = new Map<string, Map<string, Uint8Array>>();
      for (const backend of ['webgpu', 'webgl2'] as const) {
        const own = new Map<string, Uint8Array>();
        for (const name of names) {
          const out = await deepRgba(page, doc(name, precision), backend);
          expect(out.precision).toBe(precision === 'auto' ? 'perturbation-f64' : 'perturbation');
          own.set(name, out.rgba);
        }
        drawn.set(backend, own);
      }
      // the counts themselves: forced perturbation iterated each backend's own passes
      const counts = async (backend: 'webgpu' | 'webgl2') => {
        const out = await callRender(page, 'channels', doc('smooth', precision), { backend });
        if (!out.ok) throw new Error(out.error);
        return float32s(out.base64);
      };
      const a = await counts('webgpu');
      const b = await counts('webgl2');
      let equal = 0;
      for (let p = 0; p < a.length; p += 4) if (a[p] === b[p]) equal++;
      expect(equal / (a.length / 4), 'counts equal').toBeGreaterThanOrEqual(0.999);
      expect(new Set(b.filter((_, k) => k % 4 === 0)).size, 'distinct counts').toBeGreaterThan(20);
      let richest = 0;
      for (const name of names) {
        const gpu = drawn.get('webgpu')!.get(name)!;
        const gl = drawn.get('webgl2')!.get(name)!;
        const { share, worst } = within(gpu, gl, 2);
        test.info().annotations.push({
          type: `${name}: largest color difference (of 255)`,
          description: String(worst),
        });
        expect(share, `${name}: share of pixels within 2/255`).toBeGreaterThanOrEqual(0.999);
        // a trap's minimum distance is reached in the orbit's first iterations, alike for every pixel of a
        // deep view: its picture is flat; every other coloring tells at least escaped from bounded pixels
        const flat = escapeColorings.find((c) => c.id === name)!.needs.includes('trap');
        const colors = distinctColors(gl);
        if (!flat) expect(colors, `${name}: distinct colors`).toBeGreaterThan(1);
        richest = Math.max(richest, colors);
      }
      expect(richest, 'the most distinct colors of a coloring').toBeGreaterThan(50);
    });
  }
});
