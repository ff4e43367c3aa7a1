import { expect, test } from '@playwright/test';
import { iterationsOf, openApp, recentEntries, setIterations } from './steps.ts';

const notice = '.message[data-kind="notice"]';

test('two tabs editing one document: each is told of the other, and both edits survive', async ({
  context,
}) => {
  const a = await context.newPage();
  await openApp(a);
  await setIterations(a, 111);
  await a.evaluate(() => window.chaos!.flushAutosave());

  // a second tab opens the same document while the first still works on it
  const b = await context.newPage();
  await openApp(b);
  expect(await iterationsOf(b)).toBe(111);
  await setIterations(b, 222);
  await expect(a.locator(notice)).toContainText('changed in another tab');
  await setIterations(a, 333);
  await expect(b.locator(notice)).toContainText('changed in another tab');
  await Promise.all([a, b].map((p) => p.evaluate(() => window.chaos!.flushAutosave())));
  await a.close();
  await b.close();

  // the next start opens the latest edit, and the other tab's is one click away
  const c = await context.newPage();
  await openApp(c);
  expect(await iterationsOf(c)).toBe(333);
  const entries = await recentEntries(c);
  await expect(entries).toHaveCount(2);
  await expect(entries.first()).toContainText('open in this tab');
  await entries.nth(1).click();
  await expect.poll(() => iterationsOf(c)).toBe(222);
});
