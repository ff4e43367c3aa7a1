import { throwIfAborted } from '../../core/work.ts';
import type { PixelRect } from '../../fractals/line/view.ts';
import type { DeviceProfile } from '../../precision/choose.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import type { AccumulateOptions, PixelOptions, Renderer, RenderOptions, RenderStats } from '../renderer.ts';
import { MAX_TILE_SIDE } from '../tiles.ts';
import { paintDrawing, type Context2D } from './paint.ts';
import { sceneDrawing } from './sceneDrawing.ts';
import { drawingToSvg } from './svg.ts';

/**
 * The Canvas2D renderer of render method `draw` (line fractals). No three.js and no WebGL: the app and the
 * export page import this module only for `draw` scenes.
 */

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

/** Tiles of at most MAX_TILE_SIDE², rows from the top. */
export function pngTiles(width: number, height: number, side = MAX_TILE_SIDE): PixelRect[] {
  const tiles: PixelRect[] = [];
  for (let y = 0; y < height; y += side) {
    for (let x = 0; x < width; x += side) {
      tiles.push({ x, y, width: Math.min(side, width - x), height: Math.min(side, height - y) });
    }
  }
  return tiles;
}

/** SVG of the scene at its size: vector output with the same culling as the canvas. */
export function renderDrawingSvg(spec: SceneSpec): string {
  return drawingToSvg(sceneDrawing(spec));
}

export { sceneDrawing };

/**
 * The Canvas2D backend behind the renderer interface: line drawings on its canvas, RGBA tiles for PNG and
 * video export, SVG. It has no GPU: no device to report, no context to lose, no raw channels.
 */
export class DrawingRenderer implements Renderer {
  readonly backend = 'canvas2d';
  readonly device: DeviceProfile = { softwareGl: false, renderer: 'canvas2d' };
  readonly contextLost = false;

  constructor(readonly canvas: HTMLCanvasElement | OffscreenCanvas) {}

  onContextRestored(): () => void {
    return () => undefined;
  }

  async renderToCanvas(spec: SceneSpec, opts: RenderOptions = {}): Promise<RenderStats> {
    const { ms } = await renderDrawing(spec, this.canvas);
    opts.onProgress?.(1, 1);
    return { ms, compileMs: 0, tiles: 1 };
  }

  async accumulate(spec: SceneSpec, opts: AccumulateOptions): Promise<number> {
    await this.renderToCanvas(spec, opts);
    opts.onSample?.(1);
    return 1;
  }

  async renderPixels(
    spec: SceneSpec,
    opts: PixelOptions = {},
  ): Promise<{ pixels: Uint8Array | undefined; stats: RenderStats }> {
    const start = performance.now();
    const tiles = pngTiles(spec.width, spec.height);
    const canvas = new OffscreenCanvas(
      Math.min(MAX_TILE_SIDE, spec.width),
      Math.min(MAX_TILE_SIDE, spec.height),
    );
    const ctx = canvas.getContext('2d', { alpha: false, willReadFrequently: true });
    if (!ctx) throw new Error(`could not get a 2D context for a ${canvas.width}×${canvas.height} canvas`);
    const all = opts.onTile ? undefined : new Uint8Array(spec.width * spec.height * 4);
    for (const [k, tile] of tiles.entries()) {
      throwIfAborted(opts.signal);
      paintDrawing(ctx as Context2D, sceneDrawing(spec, tiles.length > 1 ? { tile } : {}));
      const data = ctx.getImageData(0, 0, tile.width, tile.height).data;
      const rgba = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
      if (all) {
        for (let row = 0; row < tile.height; row++)
          all.set(
            rgba.subarray(row * tile.width * 4, (row + 1) * tile.width * 4),
            ((tile.y + row) * spec.width + tile.x) * 4,
          );
      } else {
        // tiles go out in GL orientation, as every backend's do
        await opts.onTile!({ ...tile, y: spec.height - tile.y - tile.height }, rgba);
      }
      opts.onProgress?.(k + 1, tiles.length);
    }
    return { pixels: all, stats: { ms: performance.now() - start, compileMs: 0, tiles: tiles.length } };
  }

  renderRaw(spec: SceneSpec): Promise<{ pixels: Float32Array; stats: RenderStats }> {
    return Promise.reject(
      new Error(
        `raw channels need an escape-time scene; render method ${spec.method.id} draws lines (use png or svg)`,
      ),
    );
  }

  renderSvg(spec: SceneSpec): string {
    return renderDrawingSvg(spec);
  }

  dispose(): void {}
}
