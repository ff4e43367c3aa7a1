// Rasterizes public/favicon.svg into the PNG icons the web app manifest lists (`npx tsx scripts/make-icons.ts` when it changes).
import { readFileSync } from 'node:fs';
import { chromium } from '@playwright/test';
import { chromiumLaunchOptions } from '../e2e/browser.ts';

const svg = readFileSync(new URL('../public/favicon.svg', import.meta.url), 'utf8');
const browser = await chromium.launch(chromiumLaunchOptions());
for (const [name, size, inset] of [
  ['icon-192.png', 192, 0],
  ['icon-512.png', 512, 0],
  // a maskable icon keeps its picture inside the middle 80 %, on the icon's own background
  ['icon-maskable-512.png', 512, 0.12],
]) {
  const page = await browser.newPage({ viewport: { width: size, height: size }, deviceScaleFactor: 1 });
  const pad = Math.round(size * inset);
  await page.setContent(
    `<body style="margin:0;background:#0b1020"><div style="padding:${pad}px;width:${size - 2 * pad}px;height:${size - 2 * pad}px">${svg.replace('<svg ', '<svg width="100%" height="100%" ')}</div></body>`,
  );
  await page.screenshot({
    path: new URL(`../public/icons/${name}`, import.meta.url).pathname,
    omitBackground: inset === 0,
  });
  await page.close();
}
await browser.close();
