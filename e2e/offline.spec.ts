import { expect, test, type Request } from '@playwright/test';
import { parseDocument } from '../src/document/document.ts';
import { encodeShareHash } from '../src/document/shareUrl.ts';
import { canvasPixels, distinctColors, waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 480, height: 320 } });

/** A document unlike the default one, to open by link. */
function juliaDocument() {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'julia', c: [-0.8, 0.156], iterations: 200 },
        render: { method: 'complexPlot', center: ['0', '0'], scale: '3' },
        shader: { type: 'smooth', palette: 'ocean' },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc;
}

test('after one visit the app opens offline, renders the default scene and opens a share link', async ({
  page,
  context,
}) => {
  const inFlight = new Set<Request>();
  context.on('request', (request) => inFlight.add(request));
  context.on('requestfinished', (request) => inFlight.delete(request));
  context.on('requestfailed', (request) => inFlight.delete(request));
  await page.goto('/');
  await waitRendered(page);
  // the service worker takes the page over; three.js, loaded after the first frame, is cached on use
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null);
  await expect
    .poll(() =>
      page.evaluate(async () => {
        const names = await caches.keys();
        const precache = names.find((n) => n.includes('precache'));
        const onUse = await caches.open('chaos-on-use');
        const kept = (await onUse.keys()).map((r) => new URL(r.url).pathname);
        return {
          precached: precache ? (await (await caches.open(precache)).keys()).length > 10 : false,
          three: kept.some((p) => /\/assets\/(three|glRenderer)/.test(p)),
          ffmpeg: kept.some((p) => p.startsWith('/ffmpeg/')),
        };
      }),
    )
    .toEqual({ precached: true, three: true, ffmpeg: false }); // the ffmpeg core only once a video is made

  // the first visit's own fetches of what it loaded before the worker took over (`warmLoaded`) end before the
  // network goes: one still in flight would fail offline, and is not the offline page's
  await expect.poll(() => inFlight.size).toBe(0);
  const failed: string[] = [];
  context.on('requestfailed', (request) => failed.push(request.url()));
  await context.setOffline(true);
  await page.reload();
  await waitRendered(page);
  expect(distinctColors(await canvasPixels(page))).toBeGreaterThan(100);
  // a change after the first frame draws with three.js, which came from the cache
  await page.evaluate(() => {
    const doc = window.chaos!.getDocument();
    window.chaos!.setDocument({
      ...doc,
      keyframes: [{ ...doc.keyframes[0]!, render: { method: 'complexPlot', scale: '2' } }],
    });
  });
  await waitRendered(page);
  await page.waitForFunction(() => performance.getEntriesByName('chaos:renderer-ready').length > 0);

  const doc = juliaDocument();
  const link = await context.newPage();
  await link.goto(`/${encodeShareHash(doc)}`);
  await waitRendered(link);
  expect(await link.evaluate(() => window.chaos!.getDocument())).toEqual(doc);
  expect(distinctColors(await canvasPixels(link))).toBeGreaterThan(100);
  expect(failed).toEqual([]);
});

test('the web app manifest names the app, its icons and a standalone display', async ({ page }) => {
  await page.goto('/');
  const href = await page.locator('link[rel="manifest"]').getAttribute('href');
  expect(href).toBeTruthy();
  const manifest = (await (await page.request.get(href!)).json()) as {
    name: string;
    display: string;
    start_url: string;
    icons: { src: string; sizes: string; purpose?: string }[];
  };
  expect(manifest).toMatchObject({ name: 'Chaos', display: 'standalone', start_url: '/' });
  expect(manifest.icons.map((i) => i.sizes)).toEqual(expect.arrayContaining(['192x192', '512x512']));
  for (const icon of manifest.icons) expect((await page.request.get(icon.src)).status()).toBe(200);
});
