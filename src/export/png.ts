import type { Renderer, RenderOptions, RenderStats } from '../renderers/renderer.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';

/**
 * PNG of a scene at its own size, independent of any window: the renderer draws off screen in tiles (GPU
 * texture limit, per-draw time budget) and each tile is put straight into one OffscreenCanvas, so no
 * W×H×4 buffer exists besides the canvas itself (an 8000×8000 image would need 256 MB more).
 */
export async function renderPng(
  renderer: Renderer,
  spec: SceneSpec,
  opts: RenderOptions = {},
): Promise<{ blob: Blob; stats: RenderStats }> {
  const canvas = new OffscreenCanvas(spec.width, spec.height);
  // willReadFrequently keeps the canvas in memory (not on the GPU): putImageData of opaque pixels is exact.
  const context = canvas.getContext('2d', { willReadFrequently: true, alpha: false });
  if (!context) throw new Error(`could not create a ${spec.width}×${spec.height} canvas for the PNG`);
  const { stats } = await renderer.renderPixels(spec, {
    ...opts,
    onTile: (tile, rgba) => {
      const pixels = new Uint8ClampedArray(rgba.buffer as ArrayBuffer, rgba.byteOffset, rgba.byteLength);
      // Tiles come in GL orientation (y from the bottom); the canvas counts rows from the top.
      context.putImageData(
        new ImageData(pixels, tile.width, tile.height),
        tile.x,
        spec.height - tile.y - tile.height,
      );
    },
  });
  const blob = await canvas.convertToBlob({ type: 'image/png' });
  return { blob, stats };
}
