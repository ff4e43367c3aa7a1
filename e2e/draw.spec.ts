import { expect, test, type Page } from '@playwright/test';
import { callRender, openRenderPage } from './renderPageClient.ts';

/** Line fractals through `render.html`: non-blank images, export sizes, zoom about a point, loaded scripts. */

const TYPES = [
  'cantor',
  'cantorFunction',
  'tree',
  'koch',
  'sierpinskiTriangle',
  'sierpinskiCarpet',
  'weierstrass',
  'apollonian',
  'chaosGame',
];
const W = 320;
const H = 180;

const doc = (
  fractal: Record<string, unknown>,
  render: Record<string, unknown> = {},
  width = W,
  height = H,
) => ({
  settings: { width, height },
  keyframes: [{ fractal, render: { method: 'draw', ...render } }],
});

/** PNG bytes decoded in the page: size, share of pixels unlike the corner (background), distinct colors. */
function pngStats(page: Page, base64: string, probe: [number, number][] = [], seam = 0) {
  return page.evaluate(
    async ({ b64, points, column }) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext('2d')!;
      ctx.drawImage(bitmap, 0, 0);
      const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      const bg = [data[0]!, data[1]!, data[2]!];
      const diff = (k: number) =>
        Math.abs(data[k]! - bg[0]!) + Math.abs(data[k + 1]! - bg[1]!) + Math.abs(data[k + 2]! - bg[2]!);
      let ink = 0;
      let inkRight = 0;
      const colors = new Set<number>();
      for (let i = 0; i < data.length; i += 4) {
        if (diff(i) > 24) {
          ink++;
          if ((i / 4) % bitmap.width >= column) inkRight++;
        }
        colors.add((data[i]! << 16) | (data[i + 1]! << 8) | data[i + 2]!);
      }
      // Strongest ink in the 3×3 neighbourhood of each probe pixel.
      const near = points.map(([x, y]) => {
        let best = 0;
        for (let dy = -1; dy <= 1; dy++) {
          for (let dx = -1; dx <= 1; dx++)
            best = Math.max(best, diff(4 * ((y + dy) * bitmap.width + x + dx)));
        }
        return best;
      });
      const area = bitmap.width * bitmap.height;
      return {
        width: bitmap.width,
        height: bitmap.height,
        ink: ink / area,
        inkLeft: ink - inkRight,
        inkRight,
        colors: colors.size,
        near,
      };
    },
    { b64: base64, points: probe, column: seam },
  );
}

test.describe('line fractals (render method draw)', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  test('every line fractal renders a non-blank image at the document size', async ({ page }) => {
    for (const type of TYPES) {
      const result = await callRender(page, 'png', doc({ type }));
      expect(result.ok, `${type}: ${result.ok ? '' : result.error}`).toBe(true);
      if (!result.ok) continue;
      expect(result.renderer).toBe('canvas2d');
      const stats = await pngStats(page, result.base64);
      expect([stats.width, stats.height]).toEqual([W, H]);
      expect(stats.ink, `${type} ink`).toBeGreaterThan(0.005);
      expect(stats.colors, `${type} colors`).toBeGreaterThan(2);
    }
  });

  test('PNG (tiled beyond 4096 px) and SVG exports have the document size', async ({ page }) => {
    // The curve straddles the seam between the two tiles at x = 4096 (center chosen so it does).
    const wide = await callRender(
      page,
      'png',
      doc({ type: 'koch', variant: 'curve', depth: 5 }, { center: ['-5.32', '0'], scale: '0.4' }, 5000, 120),
    );
    expect(wide.ok).toBe(true);
    if (wide.ok) {
      const bytes = Buffer.from(wide.base64, 'base64');
      expect(bytes.readUInt32BE(16)).toBe(5000);
      expect(bytes.readUInt32BE(20)).toBe(120);
      const stats = await pngStats(page, wide.base64, [], 4096);
      expect(stats.inkLeft).toBeGreaterThan(500);
      expect(stats.inkRight).toBeGreaterThan(500);
    }
    const svg = await callRender(page, 'svg', doc({ type: 'apollonian', depth: 3 }, {}, 400, 300));
    expect(svg.ok).toBe(true);
    if (svg.ok) {
      expect(svg.svg).toContain('width="400" height="300" viewBox="0 0 400 300"');
      const size = await page.evaluate(async (text) => {
        const img = new Image();
        img.src = URL.createObjectURL(new Blob([text], { type: 'image/svg+xml' }));
        await img.decode();
        return [img.naturalWidth, img.naturalHeight];
      }, svg.svg);
      expect(size).toEqual([400, 300]);
    }
  });

  test('zooming about a point keeps the drawn geometry under it', async ({ page }) => {
    // The snowflake's top vertex (0, 1.15) sits at pixel (i, j) of the first view; zoom 8× about that point
    // (pixel contract: new center = p + (center − p)/8) and the vertex must still be drawn at (i, j).
    const center: [number, number] = [0.3, 0.9];
    const scale = 1;
    const s = scale / H;
    const i = Math.round((0 - center[0]) / s + W / 2 - 0.5);
    const j = Math.round(H / 2 - (1.15 - center[1]) / s - 0.5);
    const p = [center[0] + (i + 0.5 - W / 2) * s, center[1] + (H / 2 - j - 0.5) * s];
    const zoomed = [p[0]! + (center[0] - p[0]!) / 8, p[1]! + (center[1] - p[1]!) / 8];
    const solid = { type: 'solid', color: '#ffffff', background: '#000000' };
    const before = await callRender(page, 'png', {
      ...doc({ type: 'koch' }, { center: center.map(String), scale: String(scale) }),
      keyframes: [
        {
          fractal: { type: 'koch' },
          render: { method: 'draw', center: center.map(String), scale: String(scale) },
          shader: solid,
        },
      ],
    });
    const after = await callRender(page, 'png', {
      ...doc({ type: 'koch' }),
      keyframes: [
        {
          fractal: { type: 'koch' },
          render: { method: 'draw', center: zoomed.map(String), scale: String(scale / 8) },
          shader: solid,
        },
      ],
    });
    expect(before.ok && after.ok).toBe(true);
    if (!before.ok || !after.ok) return;
    // The vertex is drawn at (i, j) in both; a pixel 20 px inside the snowflake is empty in both.
    const a = await pngStats(page, before.base64, [
      [i, j],
      [i, j + 20],
    ]);
    const b = await pngStats(page, after.base64, [
      [i, j],
      [i, j + 20],
    ]);
    expect(a.near[0]).toBeGreaterThan(100);
    expect(b.near[0]).toBeGreaterThan(100);
    expect(a.near[1]).toBeLessThan(30);
    expect(b.near[1]).toBeLessThan(30);
  });

  test('a drawing loads no three.js and no WebGL renderer', async ({ browser }) => {
    // A fresh context: nothing cached, so every script the page needs is fetched and recorded.
    const context = await browser.newContext();
    const page = await context.newPage();
    const scripts: { url: string; text: string }[] = [];
    page.on('response', async (response) => {
      if (response.request().resourceType() !== 'script' || response.status() !== 200) return;
      scripts.push({ url: response.url(), text: await response.text() });
    });
    await openRenderPage(page);
    const result = await callRender(page, 'svg', doc({ type: 'tree' }));
    expect(result.ok).toBe(true);
    await expect
      .poll(() => scripts.some((s) => s.text.includes('render method draw needs a line fractal')))
      .toBe(true);
    expect(scripts.length).toBeGreaterThan(1);
    for (const { url, text } of scripts) {
      expect(url).not.toMatch(/glRenderer|three/i);
      expect(text, url).not.toContain('THREE.WebGLRenderer');
    }
    await context.close();
  });
});
