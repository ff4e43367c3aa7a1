import type { Renderer, RenderOptions, RenderStats } from '../renderers/renderer.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';
import { PngStream, type PngSink, type PngStreamOptions } from './pngStream.ts';

/**
 * PNG of a scene at its own size, independent of any window and of the browser's canvas limits: the
 * renderer draws off screen in tiles (GPU texture limit, per-draw time budget), a row of tiles fills one
 * band, and each band goes through the streaming encoder (`pngStream.ts`) as soon as it is complete. Memory
 * is bounded by a band (at most `BAND_BYTES` of RGBA) plus the encoder's window, never by the image.
 */

/** RGBA bytes one band may hold: tiles are planned no taller than this allows at the image's width. */
export const BAND_BYTES = 64 << 20;

export type PngRenderOptions = RenderOptions & Pick<PngStreamOptions, 'level' | 'chunkBytes' | 'pause'>;

/** Renders `spec` and sends the PNG file's bytes to `sink` in order; resolves once the last byte is taken. */
export async function renderPngStream(
  renderer: Pick<Renderer, 'renderPixels'>,
  spec: SceneSpec,
  sink: PngSink,
  opts: PngRenderOptions = {},
): Promise<RenderStats> {
  const { level, chunkBytes, pause, ...renderOpts } = opts;
  const png = new PngStream(spec.width, spec.height, sink, {
    ...(level !== undefined ? { level } : {}),
    ...(chunkBytes !== undefined ? { chunkBytes } : {}),
    ...(pause ? { pause } : {}),
  });
  const rowBytes = 4 * spec.width;
  const maxHeight = Math.max(1, Math.floor(BAND_BYTES / rowBytes));
  let band: Uint8Array | undefined;
  let bandTop = 0;
  let bandRows = 0;
  const { stats } = await renderer.renderPixels(spec, {
    ...renderOpts,
    maxTileHeight: maxHeight,
    onTile: async (tile, rgba) => {
      // Tiles come in rows from the top, each row left to right, in GL orientation (y from the bottom).
      const top = spec.height - tile.y - tile.height;
      if (tile.x === 0) {
        if (top !== png.rows)
          throw new Error(`PNG export: a tile row starts at row ${top}, expected ${png.rows}`);
        bandTop = top;
        bandRows = tile.height;
        // A tile as wide as the image is a band already: no copy.
        band = tile.width === spec.width ? undefined : new Uint8Array(rowBytes * tile.height);
      }
      if (top !== bandTop || tile.height !== bandRows) throw new Error('PNG export: tiles out of band order');
      if (band) {
        const tileRow = 4 * tile.width;
        for (let row = 0; row < tile.height; row++)
          band.set(rgba.subarray(row * tileRow, (row + 1) * tileRow), row * rowBytes + 4 * tile.x);
      }
      if (tile.x + tile.width === spec.width) {
        await png.writeRows(band ?? rgba);
        band = undefined;
      }
    },
  });
  await png.end();
  return stats;
}

/** The whole PNG as a Blob (exports small enough to hold: the compressed file, not the pixels). */
export async function renderPng(
  renderer: Pick<Renderer, 'renderPixels'>,
  spec: SceneSpec,
  opts: PngRenderOptions = {},
): Promise<{ blob: Blob; stats: RenderStats }> {
  const parts: Uint8Array<ArrayBuffer>[] = [];
  const stats = await renderPngStream(
    renderer,
    spec,
    (bytes) => void parts.push(bytes as Uint8Array<ArrayBuffer>),
    opts,
  );
  return { blob: new Blob(parts, { type: 'image/png' }), stats };
}
