import { expect, test } from '@playwright/test';
import { deflateSync, strToU8 } from 'fflate';
import { encodeShareHash, toBase64Url } from '../src/document/shareUrl.ts';
import { canvasPixels, differingFraction, waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 640, height: 400 } });

/** A document unlike the default one: a Julia set with a custom coloring. */
async function customDocument(page: import('@playwright/test').Page): Promise<void> {
  await page.evaluate(() => {
    window.chaos!.setDocument({
      keyframes: [
        {
          fractal: { type: 'julia', c: [-0.4, 0.6], iterations: 300 },
          render: { method: 'complexPlot', center: ['0.1', '-0.05'], scale: '2.2', rotation: 0.3 },
          shader: { type: 'smooth', palette: 'fire', density: 2 },
        },
      ],
    });
  });
}

test('a share URL opened in a new page reproduces the same pixels', async ({ page, context }) => {
  await page.goto('/');
  await waitRendered(page);
  await customDocument(page);
  await waitRendered(page);
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  // the address bar follows the document (writes are throttled); the page's own location is read, as the
  // address Playwright reports can lag a replaceState made a moment ago
  await expect.poll(() => page.evaluate(() => location.hash)).toBe(encodeShareHash(doc));
  const url = await page.evaluate(() => location.href);
  const pixels = await canvasPixels(page);

  const other = await context.newPage();
  await other.goto(url);
  await waitRendered(other);
  expect(await other.evaluate(() => window.chaos!.getDocument())).toEqual(doc);
  const otherPixels = await canvasPixels(other);
  expect(differingFraction(pixels, otherPixels, 1)).toBe(0);
});

test('reload restores the autosaved document', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  await customDocument(page);
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  await page.evaluate(() => window.chaos!.flushAutosave());
  await page.goto('/'); // no link in the URL: the autosave is what opens
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(doc);
});

test('a corrupted URL shows the problem and leaves the autosave intact', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  await customDocument(page);
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  await page.evaluate(() => window.chaos!.flushAutosave());

  // the page's own hash: the address Playwright reports can lag a replaceState made a moment ago
  await expect.poll(() => page.evaluate(() => location.hash)).toMatch(/^#doc=/);
  const hash = await page.evaluate(() => location.hash);
  const tampered = hash.slice(0, 12) + (hash[12] === 'A' ? 'B' : 'A') + hash.slice(13, -6);
  await page.goto('/' + tampered);
  await page.reload(); // a hash-only navigation does not reload the page
  const alert = page.locator('.message[data-kind="error"]');
  await expect(alert).toContainText('This link could not be opened');
  await expect(alert).toContainText('link:');
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(doc);

  // a link from a newer Chaos is refused by name, the open document untouched
  const newer = `#doc=${toBase64Url(deflateSync(strToU8(JSON.stringify({ format: 'chaos', version: 99 }))))}`;
  await page.evaluate((h) => (location.hash = h), newer);
  await expect(page.locator('.message[data-kind="error"]').last()).toContainText('newer Chaos (version 99)');
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(doc);

  await page.goto('/');
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(doc);
});
