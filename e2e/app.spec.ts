import { expect, test } from '@playwright/test';
import { canvasPixels, differingFraction, distinctColors, MAIN, waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 640, height: 400 } });

test('opens to a rendered default scene with the status bar filled in', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const start = Date.now();
  await page.goto('/');
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', /rendering|done/);
  const { ms } = await waitRendered(page);
  const firstFrame = await page.evaluate(
    () => performance.getEntriesByName('chaos:first-frame')[0]?.startTime ?? -1,
  );
  // timings are reported, not asserted (software rendering on a shared machine)
  console.log(
    `first frame ${firstFrame.toFixed(0)} ms after navigation; full frame draw ${ms.toFixed(0)} ms; test ${Date.now() - start} ms`,
  );
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'done');
  const img = await canvasPixels(page);
  expect(img.width).toBe(640);
  expect(img.height).toBe(400);
  expect(distinctColors(img)).toBeGreaterThan(50);
  await expect(page.locator('.status-bar [data-field="precision"]')).toHaveText('precision: float32');
  await expect(page.locator('.status-bar [data-field="time"]')).toHaveText(/\d+ ms/);
  await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(
    /^iterations: \d+ \(auto\), (0|< 0\.1|\d+\.\d) % at the limit$/,
  );
  expect(errors).toEqual([]);
});

test('editing a parameter in the panel re-renders, and undo restores the document and the image', async ({
  page,
}) => {
  await page.goto('/');
  await waitRendered(page);
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  const image = await canvasPixels(page);
  const iterations = page.locator('#fractal-iterations');
  // few enough that much of the view no longer escapes: a fitted palette keeps the colors of the rest
  await iterations.fill('4');
  await iterations.press('Enter');
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations))
    .toBe(4);
  await waitRendered(page);
  expect(differingFraction(image, await canvasPixels(page))).toBeGreaterThan(0.02);
  await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(
    /^iterations: 4, \d+\.\d % at the limit$/,
  );
  // a slider drag is one undo step, however many values it sent
  const density = page.locator('[data-field="density"] input[type="range"]');
  await page.locator('[data-tab="shader"]').click();
  const box = (await density.boundingBox())!;
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++)
    await page.mouse.move(box.x + box.width * (0.3 + 0.1 * k), box.y + box.height / 2);
  await page.mouse.up();
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.shader.density)).toBeGreaterThan(
    1,
  );
  await page.locator('[data-action="undo"]').click();
  await page.locator('[data-action="undo"]').click();
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(doc);
  await waitRendered(page);
  expect(differingFraction(image, await canvasPixels(page), 0)).toBe(0);
  await expect(iterations).toHaveValue('');
  await expect(page.locator('#fractal-iterations-auto')).toBeChecked();
  // redo from the keyboard
  await page.locator('.view').focus();
  await page.keyboard.press('Control+Shift+Z');
  await expect(iterations).toHaveValue('4');
});

test('an invalid value is refused with a message naming the field', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  const iterations = page.locator('#fractal-iterations');
  await iterations.fill('-3');
  await iterations.press('Enter');
  await expect(page.locator('[data-field="iterations"] .field-error')).toContainText(
    'iterations: expected an integer ≥ 1',
  );
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations)).toBe(
    'auto',
  );
});

test('a fixed limit that leaves most of the view at it gets a notice; the auto switch clears it', async ({
  page,
}) => {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate(() => {
    const doc = window.chaos!.getDocument();
    const keyframe = doc.keyframes[0]!;
    keyframe.fractal = { ...keyframe.fractal, iterations: 12 };
    keyframe.render = {
      ...keyframe.render,
      center: ['-0.7436438870371587', '0.131825904205312'],
      scale: '1e-3',
    };
    window.chaos!.setDocument(doc);
  });
  await waitRendered(page);
  const notices = page.locator('.status-bar [data-field="notices"]');
  await expect(notices).toContainText('most pixels reached the iteration limit of 12: try auto');
  await page.locator('#fractal-iterations-auto').check();
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations))
    .toBe('auto');
  await waitRendered(page);
  await expect(notices).not.toContainText('most pixels reached');
  await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(
    /\(auto\), (0|< 0\.1) % at the limit$/,
  );
  // switched off, auto gives way to the schema's example fixed limit
  await page.locator('#fractal-iterations-auto').uncheck();
  await expect
    .poll(() => page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations))
    .toBe(1000);
});

test('save a file, open it again: the same document', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate(() => {
    const doc = window.chaos!.getDocument();
    doc.keyframes[0]!.fractal = { ...doc.keyframes[0]!.fractal, iterations: 77 };
    window.chaos!.setDocument(doc);
  });
  const saved = await page.evaluate(() => window.chaos!.getDocument());
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.locator('[data-action="save"]').click(),
  ]);
  expect(download.suggestedFilename()).toBe('fractal.chaos.json');
  const path = await download.path();
  await page.evaluate(() => window.chaos!.setDocument({}));
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.fractal.iterations)).toBe(
    'auto',
  );
  await page.locator('input[data-role="open-file"]').setInputFiles(path);
  await expect.poll(() => page.evaluate(() => window.chaos!.getDocument())).toEqual(saved);
  // opening is not an undo step of the previous document
  await expect(page.locator('[data-action="undo"]')).toBeDisabled();
  // a broken file names the problem and changes nothing
  await page.locator('input[data-role="open-file"]').setInputFiles({
    name: 'bad.chaos.json',
    mimeType: 'application/json',
    buffer: Buffer.from('{"version": 1, "keyframes": []}'),
  });
  await expect(page.locator('.message[data-kind="error"]')).toContainText(
    'keyframes: expected at least one keyframe',
  );
  expect(await page.evaluate(() => window.chaos!.getDocument())).toEqual(saved);
});

test('the view redraws after the GPU context is lost and restored', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  const image = await canvasPixels(page);
  await page.evaluate(() => {
    const gl = document.querySelector<HTMLCanvasElement>('canvas[data-role="main"]')!.getContext('webgl2')!;
    const ext = gl.getExtension('WEBGL_lose_context')!;
    (window as unknown as { lose: WEBGL_lose_context }).lose = ext;
    ext.loseContext();
  });
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'rendering');
  await page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
  await waitRendered(page);
  expect(differingFraction(image, await canvasPixels(page), 2)).toBeLessThan(0.001);
});

test.describe('phone', () => {
  test.use({ viewport: { width: 375, height: 667 }, hasTouch: true });
  test('at 375×667 the panel is a sheet that peeks, opens by its handle and has finger-sized controls', async ({
    page,
  }) => {
    await page.goto('/');
    await waitRendered(page);
    // first open: a peek bar at the bottom edge, far narrower than the screen
    const peek = await page.locator('.panel').boundingBox();
    expect(peek!.y + peek!.height).toBeCloseTo(667, 0);
    expect(peek!.height).toBeGreaterThanOrEqual(44);
    expect(peek!.width).toBeLessThan(375 / 2);
    await expect(page.locator('[data-tab-body="fractal"]')).toBeHidden();
    // a tap on the handle opens it to half height, full width
    await page.locator('.sheet-handle').tap();
    await expect.poll(async () => (await page.locator('.panel').boundingBox())!.width).toBe(375);
    const sheet = await page.locator('.panel').boundingBox();
    expect(sheet!.x).toBe(0);
    expect(sheet!.y + sheet!.height).toBeCloseTo(667, 0);
    expect(sheet!.y).toBeGreaterThan(667 / 3);
    const tab = await page.locator('[data-tab="shader"]').boundingBox();
    expect(tab!.height).toBeGreaterThanOrEqual(44);
    const input = await page.locator('#fractal-iterations').boundingBox();
    expect(input!.height).toBeGreaterThanOrEqual(44);
    await page.locator('[data-tab="render"]').tap();
    await expect(page.locator('[data-tab-body="render"]')).toBeVisible();
    // it remembers: a reload opens it as it was left
    await page.reload();
    await waitRendered(page);
    await expect.poll(async () => (await page.locator('.panel').boundingBox())!.width).toBe(375);
    await page.locator('.sheet-handle').tap();
    await expect.poll(async () => (await page.locator('.panel').boundingBox())!.height).toBeLessThan(100);
  });
});

test('the timeline adds, duplicates, reorders, selects and deletes keyframes', async ({ page }) => {
  await page.goto('/');
  await waitRendered(page);
  const count = () => page.evaluate(() => window.chaos!.getDocument().keyframes.length);
  // one keyframe: the timeline waits behind its toolbar button
  await expect(page.locator('.timeline')).toBeHidden();
  await page.locator('[data-action="timeline"]').click();
  await page.locator('[data-action="add-keyframe"]').click();
  await expect.poll(count).toBe(2);
  // the new keyframe is selected: editing it leaves the first alone
  await page.locator('#fractal-iterations').fill('40');
  await page.locator('#fractal-iterations').press('Enter');
  const iterations = () =>
    page.evaluate(() => window.chaos!.getDocument().keyframes.map((k) => k.fractal.iterations));
  await expect.poll(iterations).toEqual(['auto', 40]);
  await page.locator('[data-action="duplicate-keyframe"]').click();
  await expect.poll(iterations).toEqual(['auto', 40, 40]);
  await page.locator('[data-action="move-earlier"]').click();
  await page.locator('[data-action="move-earlier"]').click();
  await expect.poll(iterations).toEqual([40, 'auto', 40]);
  await page.getByRole('button', { name: 'Keyframe 2' }).click();
  await expect(page.locator('#fractal-iterations-auto')).toBeChecked();
  await page.locator('[data-action="delete-keyframe"]').click();
  await expect.poll(iterations).toEqual([40, 40]);
  await expect(page.locator('.keyframe canvas.thumbnail')).toHaveCount(2);
  await expect(page.locator('[data-slot="playback"]')).toBeAttached();
});
