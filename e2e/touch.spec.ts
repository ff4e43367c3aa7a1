import { expect, test, type CDPSession, type Page } from '@playwright/test';
import { screenToPlane, type PlaneView } from '../src/ui/navigation/viewMath.ts';
import { waitRendered } from './appHelpers.ts';

/** A phone, as people hold one: touch, mobile viewport, scale 1. */
const size = { width: 375, height: 667 };
test.use({ viewport: size, hasTouch: true, isMobile: true, deviceScaleFactor: 1 });

type Point = { x: number; y: number };

async function open(page: Page): Promise<CDPSession> {
  await page.goto('/');
  await waitRendered(page);
  await page.waitForFunction(() => document.getElementById('app')?.dataset.ready === 'true');
  return page.context().newCDPSession(page);
}

async function view(page: Page): Promise<PlaneView> {
  const render = (await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.render)) as Record<
    string,
    unknown
  >;
  return {
    center: render.center as [string, string],
    scale: render.scale as string,
    rotation: render.rotation as number,
  };
}

/** Fingers moved from `from` to `to` in steps, as a real gesture reports them. */
async function gesture(cdp: CDPSession, from: Point[], to: Point[], steps = 8): Promise<void> {
  const at = (t: number) =>
    from.map((p, i) => ({ x: p.x + (to[i]!.x - p.x) * t, y: p.y + (to[i]!.y - p.y) * t, id: i }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let k = 1; k <= steps; k++)
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(k / steps) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

/** The page itself: never scrolled, never zoomed. */
function pageState(page: Page): Promise<number[]> {
  return page.evaluate(() => [scrollX, scrollY, visualViewport?.scale ?? 1]);
}

function expectSamePoint(a: [number, number], b: [number, number], scale: number, pixels = 1) {
  const tolerance = (pixels * scale) / size.height;
  expect(Math.abs(a[0] - b[0])).toBeLessThan(tolerance);
  expect(Math.abs(a[1] - b[1])).toBeLessThan(tolerance);
}

test('pinch zooms about the fingers’ midpoint, two fingers turn, one drags; the page stays put', async ({
  page,
}) => {
  const cdp = await open(page);
  const mid = { x: 190, y: 330 };
  expect(await page.evaluate(({ x, y }) => document.elementFromPoint(x, y)?.className, mid)).toBe(
    'view-canvas',
  );

  // pinch out: fingers 80 px apart spread to 160 px about the same midpoint
  const before = await view(page);
  await gesture(
    cdp,
    [
      { x: mid.x - 40, y: mid.y },
      { x: mid.x + 40, y: mid.y },
    ],
    [
      { x: mid.x - 80, y: mid.y },
      { x: mid.x + 80, y: mid.y },
    ],
  );
  await waitRendered(page);
  const pinched = await view(page);
  expect(Number(pinched.scale) / Number(before.scale)).toBeCloseTo(0.5, 2);
  expectSamePoint(screenToPlane(pinched, size, mid), screenToPlane(before, size, mid), Number(before.scale));
  expect(await pageState(page)).toEqual([0, 0, 1]);

  // two fingers turned by 30° about their midpoint
  const turn = Math.PI / 6;
  const r = 60;
  await gesture(
    cdp,
    [
      { x: mid.x - r, y: mid.y },
      { x: mid.x + r, y: mid.y },
    ],
    [
      { x: mid.x - r * Math.cos(turn), y: mid.y + r * Math.sin(turn) },
      { x: mid.x + r * Math.cos(turn), y: mid.y - r * Math.sin(turn) },
    ],
  );
  await waitRendered(page);
  const turned = await view(page);
  const delta = Math.abs(
    Math.atan2(Math.sin(turned.rotation - pinched.rotation), Math.cos(turned.rotation - pinched.rotation)),
  );
  expect(delta).toBeCloseTo(turn, 2);
  expect(Number(turned.scale) / Number(pinched.scale)).toBeCloseTo(1, 2);
  expectSamePoint(screenToPlane(turned, size, mid), screenToPlane(pinched, size, mid), Number(pinched.scale));
  expect(await pageState(page)).toEqual([0, 0, 1]);

  // one finger drags: the point under it follows it
  const start = { x: 120, y: 260 };
  const end = { x: 230, y: 400 };
  await gesture(cdp, [start], [end]);
  await waitRendered(page);
  const dragged = await view(page);
  expect(dragged.scale).toBe(turned.scale);
  expectSamePoint(
    screenToPlane(dragged, size, end),
    screenToPlane(turned, size, start),
    Number(turned.scale),
  );
  expect(await pageState(page)).toEqual([0, 0, 1]);
});

test('the sheet opens and closes by dragging its handle, and the page stays put', async ({ page }) => {
  const cdp = await open(page);
  const app = page.locator('#app');
  await expect(app).toHaveAttribute('data-panel', 'peek');
  await expect(page.locator('.sheet-handle')).toHaveAttribute('aria-expanded', 'false');
  const handle = (await page.locator('.sheet-handle').boundingBox())!;
  const grip = { x: handle.x + handle.width / 2, y: handle.y + handle.height / 2 };
  // up a little past half the screen: half height
  await gesture(cdp, [grip], [{ x: grip.x, y: grip.y - size.height * 0.45 }]);
  await expect(app).toHaveAttribute('data-panel', 'half');
  await expect(page.locator('.sheet-handle')).toHaveAttribute('aria-expanded', 'true');
  await expect(page.locator('[data-tab-body="fractal"]')).toBeVisible();
  const half = (await page.locator('.panel').boundingBox())!;
  expect(half.width).toBe(size.width);
  // further up: full height
  const top = (await page.locator('.sheet-handle').boundingBox())!;
  await gesture(cdp, [{ x: grip.x, y: top.y + 20 }], [{ x: grip.x, y: 80 }]);
  await expect(app).toHaveAttribute('data-panel', 'full');
  expect((await page.locator('.panel').boundingBox())!.height).toBeGreaterThan(half.height);
  // all the way down: back to the peek bar
  const again = (await page.locator('.sheet-handle').boundingBox())!;
  await gesture(cdp, [{ x: grip.x, y: again.y + 20 }], [{ x: grip.x, y: size.height - 10 }]);
  await expect(app).toHaveAttribute('data-panel', 'peek');
  expect(await pageState(page)).toEqual([0, 0, 1]);
});
