import { expect, test } from '@playwright/test';
import { defaultDocument } from '../../src/document/document.ts';
import { encodeShareHash } from '../../src/document/shareUrl.ts';
import { iterationsOf, openApp, recentEntries, setIterations } from './steps.ts';

const kept = '.message[data-kind="notice"]';

/** A link to a document unlike the open one. */
function sharedLink(iterations: number): string {
  const doc = defaultDocument();
  const first = doc.keyframes[0]!;
  return `/${encodeShareHash({
    ...doc,
    keyframes: [{ ...first, fractal: { ...first.fractal, iterations } }],
  })}`;
}

test('a share link opened over autosaved work keeps that work in Recent documents and says so', async ({
  context,
}) => {
  const page = await context.newPage();
  await openApp(page);
  await setIterations(page, 123);
  await page.evaluate(() => window.chaos!.flushAutosave());
  await page.close();

  // a link opened in a new tab (a link someone sent): the autosave is not the document shown
  const linked = await context.newPage();
  await openApp(linked, sharedLink(40));
  expect(await iterationsOf(linked)).toBe(40);
  await expect(linked.locator(kept)).toContainText('Recent documents');
  await setIterations(linked, 41); // the next edit goes to the link's own slot
  await linked.evaluate(() => window.chaos!.flushAutosave());

  // a link pasted into the address bar of the open tab
  await linked.evaluate((hash) => (location.hash = hash.slice(1)), sharedLink(50));
  await expect.poll(() => iterationsOf(linked)).toBe(50);
  await expect(linked.locator(kept)).toHaveCount(2);

  const entries = await recentEntries(linked);
  await expect(entries).toHaveCount(3);
  await entries.nth(2).click(); // the oldest: the work before the first link
  await expect.poll(() => iterationsOf(linked)).toBe(123);
  // reopening makes it the most recent: the first link's document is now the oldest
  const again = await recentEntries(linked);
  await expect(again.first()).toContainText('open in this tab');
  await again.nth(2).click();
  await expect.poll(() => iterationsOf(linked)).toBe(41);
});

test('a reload right after an edit keeps the edit, though the address bar has not caught up', async ({
  context,
}) => {
  const page = await context.newPage();
  await openApp(page);
  await expect.poll(() => page.evaluate(() => location.hash)).toMatch(/^#doc=/);
  const before = await page.evaluate(() => location.hash);
  await setIterations(page, 77);
  await page.evaluate(() => window.chaos!.flushAutosave());
  // the address bar follows the document a moment later: a reload within that moment carries the old one
  await expect.poll(() => page.evaluate(() => location.hash)).not.toBe(before);
  await page.evaluate((hash) => history.replaceState(history.state, '', hash), before);
  await page.reload();
  await expect(page.locator('#fractal-iterations')).toBeVisible();
  expect(await iterationsOf(page)).toBe(77);
  await expect(page.locator(kept)).toHaveCount(0);
});
