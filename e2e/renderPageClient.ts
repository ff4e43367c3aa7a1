import type { Page } from '@playwright/test';
import type { ChaosRenderApi, RenderRequestOptions } from '../src/export/renderApi.ts';

/** Helpers for specs that drive `render.html` (export, pixel contract). */

/** The still-image methods (video has its own options and spec). */
export type RenderMethodName = 'png' | 'raw' | 'rgba' | 'channels' | 'svg';

export async function openRenderPage(page: Page): Promise<void> {
  await page.goto('/render.html');
  await page.waitForFunction(() => window.chaosRender !== undefined);
}

export function callRender<M extends RenderMethodName>(
  page: Page,
  method: M,
  doc: unknown,
  opts: RenderRequestOptions = {},
): Promise<Awaited<ReturnType<ChaosRenderApi[M]>>> {
  // Documents are JSON; the JSON text crosses into the page as a string, which the page API accepts.
  const text = JSON.stringify(doc);
  return page.evaluate(({ m, d, o }): Promise<unknown> => window.chaosRender![m as RenderMethodName](d, o), {
    m: method as string,
    d: text,
    o: { ...opts },
  }) as Promise<Awaited<ReturnType<ChaosRenderApi[M]>>>;
}

/** Little-endian float32 values of a base64 payload. */
export function float32s(base64: string): Float32Array {
  const bytes = Buffer.from(base64, 'base64');
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Float32Array(bytes.byteLength / 4);
  for (let k = 0; k < out.length; k++) out[k] = view.getFloat32(4 * k, true);
  return out;
}

export { caseDocument, referenceCase, SEAHORSE } from '../tests/support/referenceCases.ts';

/** Width and height from a PNG's IHDR chunk, after checking the 8-byte signature. */
export function pngSize(bytes: Buffer): { width: number; height: number } {
  const signature = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  if (!bytes.subarray(0, 8).equals(signature)) throw new Error('not a PNG: bad signature');
  if (bytes.toString('latin1', 12, 16) !== 'IHDR') throw new Error('not a PNG: no IHDR chunk first');
  return { width: bytes.readUInt32BE(16), height: bytes.readUInt32BE(20) };
}
