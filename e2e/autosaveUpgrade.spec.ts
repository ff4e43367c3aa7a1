import { expect, test } from '@playwright/test';
import { waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 640, height: 400 } });

/** The work a first version of Chaos autosaved (one entry, `autosave/current`) opens after the upgrade. */
test('the single autosave of earlier versions opens, and is listed under Recent documents', async ({
  page,
}) => {
  await page.goto('/render.html'); // same origin, no app: nothing opens the database before the test
  await page.evaluate(async () => {
    const doc = {
      format: 'chaos',
      version: 1,
      keyframes: [{ fractal: { type: 'mandelbrot', iterations: 321 }, render: { method: 'complexPlot' } }],
    };
    await new Promise<void>((resolve, reject) => {
      const open = indexedDB.open('chaos', 1);
      open.onupgradeneeded = () => open.result.createObjectStore('autosave');
      open.onerror = () => reject(open.error);
      open.onsuccess = () => {
        const tx = open.result.transaction('autosave', 'readwrite');
        tx.objectStore('autosave').put(JSON.stringify(doc), 'current');
        tx.oncomplete = () => (open.result.close(), resolve());
      };
    });
    localStorage.setItem('chaos:opening-renderer', 'webgl2');
  });
  await page.goto('/');
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations)).toBe(321);
  await page.locator('[data-action="recent"]').click();
  await expect(page.locator('[data-role="recent-documents"] .recent-open')).toHaveCount(1);
});
