import { expect, test, type Page } from '@playwright/test';
import { screenToPlane, type PlaneView } from '../src/ui/navigation/viewMath.ts';
import {
  canvasPixels,
  distinctColors,
  foldPanel,
  MAIN,
  shareUrl,
  waitRendered,
  type Pixels,
} from './appHelpers.ts';

/** The app with line-fractal documents: share links, navigation on a drawing, dropped files, thumbnails. */

const size = { width: 640, height: 400 };
test.use({ viewport: size });

const koch = {
  keyframes: [
    {
      fractal: { type: 'koch' },
      render: { method: 'draw', center: ['0', '0'], scale: '2.5', rotation: 0 },
    },
  ],
};

async function view(page: Page): Promise<PlaneView> {
  const render = await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.render);
  return {
    center: render.center as [string, string],
    scale: render.scale as string,
    rotation: render.rotation as number,
  };
}

/** Opens a share link, waits for its drawing and folds the panel away so pointer input lands on the view. */
async function openLink(page: Page, doc: unknown): Promise<void> {
  await page.goto(shareUrl(doc));
  await waitRendered(page);
  await foldPanel(page);
}

/** Summed channel distance of a pixel from the background (the top-left corner). */
function ink(img: Pixels, x: number, y: number): number {
  const k = (y * img.width + x) * 4;
  return (
    Math.abs(img.data[k]! - img.data[0]!) +
    Math.abs(img.data[k + 1]! - img.data[1]!) +
    Math.abs(img.data[k + 2]! - img.data[2]!)
  );
}

/** Strongest ink within `r` pixels of (x, y). */
function inkNear(img: Pixels, x: number, y: number, r = 1): number {
  let best = 0;
  for (let dy = -r; dy <= r; dy++)
    for (let dx = -r; dx <= r; dx++) best = Math.max(best, ink(img, x + dx, y + dy));
  return best;
}

function expectSamePoint(a: [number, number], b: [number, number], scale: number): void {
  const pixel = scale / size.height;
  expect(Math.abs(a[0] - b[0])).toBeLessThan(1e-6 * pixel + 1e-15);
  expect(Math.abs(a[1] - b[1])).toBeLessThan(1e-6 * pixel + 1e-15);
}

test('a share link of a Koch curve draws it and loads no three.js or WebGL renderer', async ({ browser }) => {
  // a fresh context: nothing cached, so every script the page runs is fetched and recorded
  const context = await browser.newContext({ viewport: size });
  const page = await context.newPage();
  const scripts: { url: string; text: string }[] = [];
  page.on('response', async (response) => {
    if (response.request().resourceType() !== 'script' || response.status() !== 200) return;
    scripts.push({ url: response.url(), text: await response.text() });
  });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(shareUrl(koch));
  await waitRendered(page);
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.type)).toBe('koch');
  const img = await canvasPixels(page);
  expect(img.width).toBe(size.width);
  let inked = 0;
  for (let y = 0; y < img.height; y++) for (let x = 0; x < img.width; x++) if (ink(img, x, y) > 24) inked++;
  expect(inked / (img.width * img.height)).toBeGreaterThan(0.002);
  // the timeline and the panel arrived too: the whole app is there, and still no WebGL code
  await expect(page.locator('.keyframe canvas.thumbnail')).toHaveCount(1);
  await expect(page.locator('[data-tab="fractal"]')).toBeVisible();
  expect(scripts.length).toBeGreaterThan(1);
  for (const { url, text } of scripts) {
    expect(url).not.toMatch(/glRenderer|deepRenderer|three/i);
    expect(text, url).not.toContain('THREE.WebGLRenderer');
  }
  expect(
    await page.locator('canvas[data-role="main"]').evaluate((c) => (c as HTMLCanvasElement).hidden),
  ).toBe(false);
  expect(errors).toEqual([]);
  await context.close();
});

test('a wheel zoom on a drawing keeps the geometry under the pointer', async ({ page }) => {
  await openLink(page, koch);
  const before = await view(page);
  const img = await canvasPixels(page);
  // a point on the curve, left of the center and clear of the toolbar and dock
  let cursor: { x: number; y: number } | undefined;
  for (let y = 120; y < 300 && !cursor; y++)
    for (let x = 140; x < 300 && !cursor; x++) if (ink(img, x, y) > 100) cursor = { x, y };
  expect(cursor).toBeDefined();
  await page.mouse.move(cursor!.x, cursor!.y);
  await page.mouse.wheel(0, -240);
  await waitRendered(page);
  const after = await view(page);
  expect(Number(after.scale)).toBeLessThan(Number(before.scale) * 0.8);
  expectSamePoint(
    screenToPlane(after, size, cursor!),
    screenToPlane(before, size, cursor!),
    Number(after.scale),
  );
  const zoomed = await canvasPixels(page);
  expect(inkNear(zoomed, cursor!.x, cursor!.y)).toBeGreaterThan(100);
  // and the picture did change: away from the pointer the curve moved
  let moved = 0;
  for (let y = 0; y < img.height; y += 2)
    for (let x = 0; x < img.width; x += 2) if (ink(img, x, y) > 100 !== ink(zoomed, x, y) > 100) moved++;
  expect(moved).toBeGreaterThan(100);
});

test.describe('touch', () => {
  test.use({ hasTouch: true });
  test('a double tap zooms in twofold about the tap point', async ({ page }) => {
    await openLink(page, koch);
    const before = await view(page);
    const cdp = await page.context().newCDPSession(page);
    // with touch the dock sits mid-screen and the panel is a sheet below: tap on the view between them
    const tap = { x: 250, y: 285 };
    expect(await page.evaluate(({ x, y }) => document.elementFromPoint(x, y)?.className, tap)).toBe(
      'view-canvas',
    );
    // each event stamped with its own time (seconds since the epoch), so the two taps are 60 ms apart however
    // late a loaded machine delivers them
    const tapOnce = async (at: number) => {
      const touchPoints = [{ ...tap, id: 0 }];
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints, timestamp: at });
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [], timestamp: at + 0.02 });
    };
    // a single tap changes nothing, so tap again until the double tap registers (once: the scale is then
    // exactly half)
    for (let attempt = 0; attempt < 4; attempt++) {
      const at = Date.now() / 1000;
      await tapOnce(at);
      await tapOnce(at + 0.06);
      if ((await view(page)).scale !== before.scale) break;
    }
    expect(Number((await view(page)).scale)).toBeCloseTo(Number(before.scale) / 2, 12);
    const after = await view(page);
    expectSamePoint(screenToPlane(after, size, tap), screenToPlane(before, size, tap), Number(after.scale));
    expect(after.rotation).toBe(before.rotation);
    await waitRendered(page);
    // one double tap is one undo step
    await page.locator('[data-action="undo"]').click();
    expect(await view(page)).toEqual(before);
  });
});

/** Drops a file onto the page the way a browser does: a DataTransfer holding it, on a 'drop' event. */
async function dropFile(page: Page, name: string, text: string): Promise<void> {
  const transfer = await page.evaluateHandle(
    ({ name, text }) => {
      const data = new DataTransfer();
      data.items.add(new File([text], name, { type: 'application/json' }));
      return data;
    },
    { name, text },
  );
  await page.dispatchEvent('body', 'dragover', { dataTransfer: transfer });
  await page.dispatchEvent('body', 'drop', { dataTransfer: transfer });
}

test('dropping a .chaos.json file opens it; a bad one names the problem and changes nothing', async ({
  page,
}) => {
  await page.goto('/');
  await waitRendered(page);
  await dropFile(
    page,
    'tree.chaos.json',
    JSON.stringify({ keyframes: [{ fractal: { type: 'tree' }, render: { method: 'draw' } }] }),
  );
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.type))
    .toBe('tree');
  await waitRendered(page);
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'done');
  expect(distinctColors(await canvasPixels(page))).toBeGreaterThan(1);
  // opening a file is not an undo step of the previous document
  await expect(page.locator('[data-action="undo"]')).toBeDisabled();
  const opened = await page.evaluate(() => window.chaos!.getDocument());

  await dropFile(
    page,
    'broken.chaos.json',
    '{"version": 1, "keyframes": [{"fractal": {"type": "koch", "depth": -4}}]}',
  );
  await expect(page.locator('.message[data-kind="error"]')).toContainText(
    '"broken.chaos.json" could not be opened',
  );
  await expect(page.locator('.message[data-kind="error"]')).toContainText(
    'keyframes[0].fractal.depth: expected an integer ≥ 0',
  );
  await dropFile(page, 'notes.chaos.json', 'not json at all');
  await expect(page.locator('.message[data-kind="error"]').last()).toContainText('not valid JSON');
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(opened);
  await expect(page.locator('body')).not.toHaveClass(/dropping/);
});

test('the timeline shows a non-blank thumbnail of every keyframe', async ({ page }) => {
  await page.goto(
    shareUrl({
      keyframes: [
        { fractal: { type: 'mandelbrot', iterations: 200 } },
        { fractal: { type: 'sierpinskiTriangle' }, render: { method: 'draw' } },
      ],
    }),
  );
  await waitRendered(page);
  const thumbs = page.locator('.keyframe canvas.thumbnail');
  await expect(thumbs).toHaveCount(2);
  for (let k = 0; k < 2; k++) {
    await expect
      .poll(() =>
        thumbs.nth(k).evaluate((canvas) => {
          const c = canvas as HTMLCanvasElement;
          const data = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
          const colors = new Set<number>();
          for (let i = 0; i < data.length; i += 4)
            colors.add((data[i]! << 16) | (data[i + 1]! << 8) | data[i + 2]!);
          return colors.size;
        }),
      )
      .toBeGreaterThan(k === 0 ? 20 : 1);
  }
});
