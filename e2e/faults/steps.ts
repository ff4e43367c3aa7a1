import { expect, type Page } from '@playwright/test';
import { openPanel } from '../appHelpers.ts';

/**
 * Opens the app at `url` and waits for the panel. The view is small (these tests are about documents, not
 * pixels), wide enough by default for the desktop layout.
 */
export async function openApp(page: Page, url = '/', size = { width: 800, height: 500 }): Promise<void> {
  await page.setViewportSize(size);
  await page.goto(url);
  await openPanel(page); // a phone-sized view starts with the panel folded
  await expect(page.locator('#fractal-iterations')).toBeVisible();
}

/** An edit as a user makes it: a new value typed into the iterations field and Enter. */
export async function setIterations(page: Page, n: number): Promise<void> {
  const field = page.locator('#fractal-iterations');
  await field.fill(String(n));
  await field.press('Enter');
}

export const iterationsOf = (page: Page): Promise<unknown> =>
  page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations);

/** The entries of the Recent documents list, opened from the toolbar. */
export async function recentEntries(page: Page) {
  await page.locator('[data-action="recent"]').click();
  const entries = page.locator('[data-role="recent-documents"] .recent-open');
  await expect(entries.first()).toBeVisible();
  return entries;
}
