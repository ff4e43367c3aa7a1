import { test } from '@playwright/test';
test('shot', async ({ page }) => {
  for (const [w, h, name] of [[900, 560, 'desk'], [375, 667, 'phone']] as const) {
    await page.setViewportSize({ width: w, height: h });
    await page.goto('/');
    await page.waitForFunction(() => window.chaos !== undefined && document.getElementById('app')?.dataset.ready === 'true');
    await page.evaluate(() => window.chaos!.whenRendered());
    const t = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => `${r.name.split('/').pop()} ${r.startTime.toFixed(0)}-${r.responseEnd.toFixed(0)}`).join('\n'));
    console.log(t, await page.evaluate(() => performance.getEntriesByName('chaos:first-frame')[0]?.startTime));
    await page.screenshot({ path: `/tmp/h4-${name}.png` });
  }
});
