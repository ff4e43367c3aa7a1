import type { PixelRect } from '../../fractals/line/view.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import { paintDrawing, type Context2D } from './paint.ts';
import { sceneDrawing } from './sceneDrawing.ts';
import { drawingToSvg } from './svg.ts';

/**
 * The Canvas2D renderer of render method `draw` (line fractals). No three.js and no WebGL: the app and the
 * export page import this module only for `draw` scenes.
 */

/** Side of one tile of a PNG export: below every browser's canvas limits. */
export const PNG_TILE = 4096;

function context(canvas: HTMLCanvasElement | OffscreenCanvas): Context2D {
  const ctx = canvas.getContext('2d', { alpha: false }) as Context2D | null;
  if (!ctx) throw new Error(`could not get a 2D context for a ${canvas.width}×${canvas.height} canvas`);
  return ctx;
}

/** Draws the scene into the canvas (resized to the scene's size when it differs). */
export async function renderDrawing(
  spec: SceneSpec,
  canvas: HTMLCanvasElement | OffscreenCanvas,
): Promise<{ ms: number }> {
  const start = performance.now();
  if (canvas.width !== spec.width) canvas.width = spec.width;
  if (canvas.height !== spec.height) canvas.height = spec.height;
  paintDrawing(context(canvas), sceneDrawing(spec));
  return { ms: performance.now() - start };
}

/** Tiles of at most PNG_TILE², rows from the top. */
export function pngTiles(width: number, height: number, side = PNG_TILE): PixelRect[] {
  const tiles: PixelRect[] = [];
  for (let y = 0; y < height; y += side) {
    for (let x = 0; x < width; x += side) {
      tiles.push({ x, y, width: Math.min(side, width - x), height: Math.min(side, height - y) });
    }
  }
  return tiles;
}

/**
 * PNG at the scene's size through an OffscreenCanvas. Beyond one tile, each tile is drawn on its own
 * canvas with its own culling and copied into place, so no canvas exceeds the per-canvas limit while drawing.
 */
export async function renderDrawingPng(spec: SceneSpec): Promise<Blob> {
  const target = new OffscreenCanvas(spec.width, spec.height);
  const ctx = context(target);
  const tiles = pngTiles(spec.width, spec.height);
  if (tiles.length === 1) {
    paintDrawing(ctx, sceneDrawing(spec));
  } else {
    const tileCanvas = new OffscreenCanvas(Math.min(PNG_TILE, spec.width), Math.min(PNG_TILE, spec.height));
    const tileCtx = context(tileCanvas);
    for (const tile of tiles) {
      paintDrawing(tileCtx, sceneDrawing(spec, { tile }));
      ctx.drawImage(tileCanvas, 0, 0, tile.width, tile.height, tile.x, tile.y, tile.width, tile.height);
    }
  }
  return target.convertToBlob({ type: 'image/png' });
}

/** SVG of the scene at its size: vector output with the same culling as the canvas. */
export function renderDrawingSvg(spec: SceneSpec): string {
  return drawingToSvg(sceneDrawing(spec));
}

export { sceneDrawing };
