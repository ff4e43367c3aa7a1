import { sampleFrame } from '../../document/animation/timeline.ts';
import type { ChaosDocument } from '../../document/schema.ts';
import type { GLRenderer } from '../../renderers/webgl2/glRenderer.ts';
import { keyframeScene, type SceneSpec } from '../../scene/sceneSpec.ts';
import type { VideoConfig } from './videoConfig.ts';

/**
 * Renders the frames of an animation off screen at the video's size (never the window's): GPU scenes
 * through a WebGL2 context of their own, line drawings through the canvas2d module.
 */
export interface FrameRenderer {
  /** RGBA8 rows from the top, width × height × 4 bytes. */
  render(frame: number, signal?: AbortSignal): Promise<Uint8Array>;
  /** Frees the GPU context at once (the export holds no GPU memory after this). */
  dispose(): void;
}

interface DrawingModule {
  renderDrawingPng(spec: SceneSpec): Promise<Blob>;
}

// Loaded only when a drawing document is exported; the module is optional in a build.
const drawingModules = import.meta.glob<DrawingModule>('../../renderers/canvas2d/index.ts');

export function createFrameRenderer(doc: ChaosDocument, config: VideoConfig): FrameRenderer {
  let gl: Promise<GLRenderer> | undefined;
  let disposed = false;
  const size = { width: config.width, height: config.height };

  const webgl = () => {
    gl ??= import('../../renderers/webgl2/glRenderer.ts').then(
      ({ GLRenderer }) => new GLRenderer(new OffscreenCanvas(1, 1)),
    );
    return gl;
  };

  return {
    async render(frame, signal) {
      if (disposed) throw new Error('the frame renderer was disposed');
      const spec = keyframeScene(sampleFrame(doc, frame), size);
      if (spec.renderer === 'canvas2d') return drawingPixels(spec);
      const { pixels } = await (await webgl()).renderPixels(spec, signal ? { signal } : {});
      return pixels!;
    },
    dispose() {
      disposed = true;
      void gl?.then((renderer) => {
        renderer.dispose();
        renderer.three.forceContextLoss();
      });
    },
  };
}

async function drawingPixels(spec: SceneSpec): Promise<Uint8Array> {
  const load = Object.values(drawingModules)[0];
  if (!load) throw new Error('line drawings cannot be rendered: this build has no canvas2d renderer');
  const blob = await (await load()).renderDrawingPng(spec);
  const bitmap = await createImageBitmap(blob);
  const canvas = new OffscreenCanvas(spec.width, spec.height);
  const context = canvas.getContext('2d', { willReadFrequently: true })!;
  context.drawImage(bitmap, 0, 0, spec.width, spec.height);
  bitmap.close();
  const data = context.getImageData(0, 0, spec.width, spec.height).data;
  return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
}
