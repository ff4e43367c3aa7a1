import { expect, test, type Page } from '@playwright/test';
import { screenToPlane, type PlaneView } from '../src/ui/navigation/viewMath.ts';
import { canvasPixels, crop, differingFraction, foldPanel, waitRendered } from './appHelpers.ts';

const size = { width: 640, height: 400 };
test.use({ viewport: size });

async function view(page: Page): Promise<PlaneView> {
  const render = await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.render);
  return {
    center: render.center as [string, string],
    scale: render.scale as string,
    rotation: render.rotation as number,
  };
}

async function open(page: Page, rotation: number): Promise<void> {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate((rotation) => {
    const doc = window.chaos!.getDocument();
    doc.keyframes[0]!.render = { ...doc.keyframes[0]!.render, rotation, center: ['-0.6', '0.1'], scale: '2' };
    // the fixed palette mapping: a palette fitted to the view recolors a moved picture, which would hide
    // whether its pixels moved by the dragged distance
    doc.keyframes[0]!.shader = { ...doc.keyframes[0]!.shader, fit: 'cycle' };
    window.chaos!.setDocument(doc);
  }, rotation);
  await waitRendered(page);
  // the panel and toolbar float over the canvas: collapse the panel so drags land on the view
  await foldPanel(page);
}

function expectSamePoint(a: [number, number], b: [number, number], scale: number) {
  // a millionth of a pixel: the decimal center keeps that many digits
  const pixel = scale / size.height;
  expect(Math.abs(a[0] - b[0])).toBeLessThan(1e-6 * pixel + 1e-15);
  expect(Math.abs(a[1] - b[1])).toBeLessThan(1e-6 * pixel + 1e-15);
}

for (const rotation of [0, 0.7]) {
  test(`a drag moves the view by exactly the dragged distance (rotation ${rotation}, 640×400)`, async ({
    page,
  }) => {
    await open(page, rotation);
    const before = await view(page);
    const pixelsBefore = await canvasPixels(page);
    const from = { x: 200, y: 150 };
    const to = { x: 260, y: 190 };
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    await page.mouse.move(230, 170, { steps: 3 });
    await page.mouse.move(to.x, to.y, { steps: 3 });
    await page.mouse.up();
    await waitRendered(page);
    const after = await view(page);
    expect(after.rotation).toBeCloseTo(rotation, 12);
    expect(after.scale).toBe(before.scale);
    expectSamePoint(screenToPlane(after, size, to), screenToPlane(before, size, from), 2);
    // the picture moved by (60, 40) pixels: compare the overlapping part
    const pixelsAfter = await canvasPixels(page);
    const moved = differingFraction(
      crop(pixelsBefore, 20, 20, 500, 300),
      crop(pixelsAfter, 80, 60, 500, 300),
      24,
    );
    expect(moved).toBeLessThan(0.02);
    // and it really moved: unshifted, the same windows differ
    expect(
      differingFraction(crop(pixelsBefore, 20, 20, 500, 300), crop(pixelsAfter, 20, 20, 500, 300), 24),
    ).toBeGreaterThan(0.1);
    // one drag is one undo step
    await page.locator('[data-action="undo"]').click();
    expect(await view(page)).toEqual(before);
  });
}

test('a wheel step keeps the point under the cursor fixed', async ({ page }) => {
  await open(page, 0.7);
  const before = await view(page);
  const cursor = { x: 450, y: 120 };
  await page.mouse.move(cursor.x, cursor.y);
  await page.mouse.wheel(0, -120);
  await waitRendered(page);
  const after = await view(page);
  expect(Number(after.scale)).toBeLessThan(Number(before.scale));
  expectSamePoint(
    screenToPlane(after, size, cursor),
    screenToPlane(before, size, cursor),
    Number(after.scale),
  );
});

test('keys pan, zoom, rotate and reset the view', async ({ page }) => {
  await open(page, 0);
  await page.locator('.view').focus();
  const before = await view(page);
  await page.keyboard.press('ArrowRight');
  const panned = await view(page);
  expect(Number(panned.center[0])).toBeCloseTo(Number(before.center[0]) + 0.1 * 2, 9);
  await page.keyboard.press('+');
  expect(Number((await view(page)).scale)).toBeCloseTo(2 / 1.25, 12);
  await page.keyboard.press(']');
  expect((await view(page)).rotation).not.toBe(0);
  await page.keyboard.press('0');
  // the method's default view, widened to show the document's 16:9 frame whole in the 640×400 view
  const reset = await view(page);
  expect({ center: reset.center, rotation: reset.rotation }).toEqual({ center: ['-0.5', '0'], rotation: 0 });
  expect(Number(reset.scale)).toBeCloseTo((2.5 * (16 / 9)) / (640 / 400), 12);
});

test.describe('touch', () => {
  test.use({ hasTouch: true });
  test('a two-finger pinch zooms about the midpoint', async ({ page }) => {
    await open(page, 0.7);
    const before = await view(page);
    const cdp = await page.context().newCDPSession(page);
    const touch = async (type: 'touchStart' | 'touchMove' | 'touchEnd', points: { x: number; y: number }[]) =>
      cdp.send('Input.dispatchTouchEvent', {
        type,
        touchPoints: points.map((p, id) => ({ x: p.x, y: p.y, id })),
      });
    // below the touch layout's dock, which covers the top of the view
    const FINGER_Y = 320;
    const a0 = { x: 260, y: FINGER_Y };
    const b0 = { x: 360, y: FINGER_Y };
    await touch('touchStart', [a0, b0]);
    for (let k = 1; k <= 4; k++)
      await touch('touchMove', [
        { x: 260 - 25 * k, y: FINGER_Y },
        { x: 360 + 25 * k, y: FINGER_Y },
      ]);
    await touch('touchEnd', []);
    await waitRendered(page);
    const after = await view(page);
    // fingers 100 px apart went to 300 px apart: three times closer, about the unchanged midpoint
    expect(Number(after.scale)).toBeCloseTo(Number(before.scale) / 3, 9);
    const mid = { x: 310, y: FINGER_Y };
    expectSamePoint(screenToPlane(after, size, mid), screenToPlane(before, size, mid), Number(after.scale));
    expect(after.rotation).toBeCloseTo(0.7, 9);
  });
});

test('a moving view draws reduced-resolution previews, then refines to full resolution', async ({ page }) => {
  await open(page, 0);
  await page.evaluate(() => performance.clearMeasures());
  await page.mouse.move(200, 200);
  await page.mouse.down();
  const start = Date.now();
  let widths = new Set<number>();
  for (let k = 1; k <= 40; k++) {
    await page.mouse.move(200 + 4 * k, 200 + 2 * k);
    if (k % 10 === 0)
      widths.add(
        await page.evaluate(
          () => document.querySelector<HTMLCanvasElement>('canvas[data-role="main"]')!.width,
        ),
      );
  }
  const seconds = (Date.now() - start) / 1000;
  const previews = await page.evaluate(() => performance.getEntriesByName('chaos:preview').length);
  await page.mouse.up();
  await waitRendered(page);
  console.log(
    `moving: ${previews} preview frames in ${seconds.toFixed(2)} s = ${(previews / seconds).toFixed(1)} fps at widths ${[...widths].join(', ')}`,
  );
  expect(previews).toBeGreaterThan(0);
  expect(Math.max(...widths)).toBeLessThan(640);
  widths = new Set([
    await page.evaluate(() => document.querySelector<HTMLCanvasElement>('canvas[data-role="main"]')!.width),
  ]);
  expect([...widths]).toEqual([640]);
  expect(await page.evaluate(() => performance.getEntriesByName('chaos:full').length)).toBeGreaterThan(0);
});
