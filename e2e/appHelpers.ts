import type { Page } from '@playwright/test';

/** The main canvas: the one carrying `data-render-state`. */
export const MAIN = 'canvas[data-role="main"]';

export async function waitRendered(page: Page): Promise<{ ms: number }> {
  await page.waitForFunction(() => window.chaos !== undefined);
  return page.evaluate(() => window.chaos!.whenRendered());
}

/** RGBA of the main canvas as drawn (WebGL canvases keep their buffer: preserveDrawingBuffer). */
export async function canvasPixels(page: Page): Promise<{ width: number; height: number; data: number[] }> {
  return page.evaluate((selector) => {
    const source = document.querySelector<HTMLCanvasElement>(selector)!;
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d')!;
    ctx.drawImage(source, 0, 0);
    return { width: copy.width, height: copy.height, data: Array.from(ctx.getImageData(0, 0, copy.width, copy.height).data) };
  }, MAIN);
}

/** Fraction of pixels whose channels differ by more than `tolerance`. */
export function differingFraction(a: { data: number[] }, b: { data: number[] }, tolerance = 8): number {
  let differ = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (
      Math.abs(a.data[i]! - b.data[i]!) > tolerance ||
      Math.abs(a.data[i + 1]! - b.data[i + 1]!) > tolerance ||
      Math.abs(a.data[i + 2]! - b.data[i + 2]!) > tolerance
    ) {
      differ++;
    }
  }
  return differ / (a.data.length / 4);
}

/** Distinct colors in an image: a rendered fractal has many, a blank canvas one. */
export function distinctColors(img: { data: number[] }): number {
  const seen = new Set<number>();
  for (let i = 0; i < img.data.length; i += 4) seen.add((img.data[i]! << 16) | (img.data[i + 1]! << 8) | img.data[i + 2]!);
  return seen.size;
}
