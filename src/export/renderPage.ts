import type { GLRenderer, RenderStats } from '../renderers/webgl2/glRenderer.ts';
import { awaitsDevice, type SceneSpec } from '../scene/sceneSpec.ts';
import { yieldToBrowser } from '../renderers/webgl2/fullScreen.ts';
import { blobToBase64, bytesToBase64 } from './base64.ts';
import { prepareRender, type PreparedRender } from './prepare.ts';
import { exportRaw, float32LE } from './raw.ts';
import { cancelVideo, videoRequest, videoStatus } from './video/videoRequest.ts';
import type {
  Base64Payload,
  DeepRenderInfo,
  ChaosRenderApi,
  RenderFailure,
  RenderInfo,
  RenderRequestOptions,
  RenderResult,
} from './renderApi.ts';

/**
 * Entry of `render.html`: a page with no UI that renders documents on request through `window.chaosRender`
 * (see `renderApi.ts`). The command line and the browser tests drive it; sizes come from the document, never
 * from the window.
 */

/** What H5's canvas2d renderer provides for line drawings (render method `draw`). */
interface DrawingModule {
  renderDrawingPng(spec: SceneSpec): Promise<Blob>;
  renderDrawingSvg(spec: SceneSpec): string;
}

// A glob instead of an import: the drawing renderer is optional and loaded only by drawing scenes.
const drawingModules = import.meta.glob<DrawingModule>('../renderers/canvas2d/index.ts');

let glRenderer: GLRenderer | undefined;

/** The page's renderer; a new one (and context) when the last one's context was lost and not restored. */
async function webgl(): Promise<GLRenderer> {
  if (glRenderer && !glRenderer.three.getContext().isContextLost()) return glRenderer;
  const { GLRenderer } = await import('../renderers/webgl2/glRenderer.ts');
  // The canvas only hosts the context: every export draws into render targets of the scene's size.
  glRenderer = new GLRenderer(new OffscreenCanvas(1, 1));
  return glRenderer;
}

async function drawing(): Promise<DrawingModule> {
  const load = Object.values(drawingModules)[0];
  if (!load) throw new Error('line drawings cannot be rendered: this build has no canvas2d renderer');
  return load();
}

function info(
  prepared: PreparedRender,
  stats: Pick<RenderStats, 'ms' | 'compileMs' | 'tiles'> & {
    readonly corrected?: number;
  } & Partial<DeepRenderInfo>,
): RenderInfo {
  const { referenceMs, referenceLength, blaMs, blaLevels, correctMs, backwardMax } = stats;
  const deep =
    referenceMs !== undefined &&
    referenceLength !== undefined &&
    blaMs !== undefined &&
    blaLevels !== undefined &&
    correctMs !== undefined &&
    backwardMax !== undefined
      ? { deep: { referenceMs, referenceLength, blaMs, blaLevels, correctMs, backwardMax } }
      : {};
  return {
    ...(stats.corrected === undefined ? {} : { corrected: stats.corrected }),
    ...deep,
    ok: true,
    width: prepared.spec.width,
    height: prepared.spec.height,
    renderMs: stats.ms,
    compileMs: stats.compileMs,
    tiles: stats.tiles,
    backend: prepared.backend,
    precision: prepared.spec.precision,
    renderer: prepared.spec.renderer,
    notices: prepared.notices,
  };
}

function gpuOnly(prepared: PreparedRender, what: string): RenderFailure | undefined {
  if (prepared.spec.renderer === 'webgl2') return undefined;
  return {
    ok: false,
    error: `${what} needs an escape-time scene; render method ${prepared.spec.method.id} draws lines (use png or svg)`,
  };
}

async function png(prepared: PreparedRender): Promise<RenderResult<Base64Payload>> {
  if (prepared.spec.renderer === 'canvas2d') {
    const module = await drawing();
    const start = performance.now();
    const blob = await module.renderDrawingPng(prepared.spec);
    const ms = performance.now() - start;
    return { ...info(prepared, { ms, compileMs: 0, tiles: 1 }), base64: await blobToBase64(blob) };
  }
  const { renderPng } = await import('./png.ts');
  const { blob, stats } = await renderPng(await webgl(), prepared.spec, { pause: yieldToBrowser });
  return { ...info(prepared, stats), base64: await blobToBase64(blob) };
}

/** The PNG's bytes, base64 in pieces of this size, to the page's function `sink` (a streaming export). */
const SINK_BYTES = 4 << 20;

type Sink = (base64: string) => Promise<unknown>;

async function pngTo(
  prepared: PreparedRender,
  sinkName: string,
): Promise<RenderResult<{ readonly bytes: number }>> {
  const sink = (window as unknown as Record<string, unknown>)[sinkName];
  if (typeof sink !== 'function') return { ok: false, error: `sink: the page has no function ${sinkName}` };
  let bytes = 0;
  const send = async (piece: Uint8Array) => {
    bytes += piece.length;
    await (sink as Sink)(await bytesToBase64(piece));
  };
  if (prepared.spec.renderer === 'canvas2d') {
    const module = await drawing();
    const start = performance.now();
    const blob = await module.renderDrawingPng(prepared.spec);
    const ms = performance.now() - start;
    await send(new Uint8Array(await blob.arrayBuffer()));
    return { ...info(prepared, { ms, compileMs: 0, tiles: 1 }), bytes };
  }
  const { renderPngStream } = await import('./png.ts');
  const stats = await renderPngStream(await webgl(), prepared.spec, send, {
    chunkBytes: SINK_BYTES,
    pause: yieldToBrowser,
  });
  return { ...info(prepared, stats), bytes };
}

async function rgba(prepared: PreparedRender): Promise<RenderResult<Base64Payload>> {
  if (prepared.spec.renderer === 'canvas2d') {
    const module = await drawing();
    const start = performance.now();
    const blob = await module.renderDrawingPng(prepared.spec);
    const ms = performance.now() - start;
    const bitmap = await createImageBitmap(blob);
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d', { willReadFrequently: true })!;
    context.drawImage(bitmap, 0, 0);
    const data = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
    return {
      ...info(prepared, { ms, compileMs: 0, tiles: 1 }),
      base64: await bytesToBase64(new Uint8Array(data.buffer)),
    };
  }
  const { pixels, stats } = await (await webgl()).renderPixels(prepared.spec);
  return { ...info(prepared, stats), base64: await bytesToBase64(pixels!) };
}

async function raw(prepared: PreparedRender): Promise<RenderResult<Base64Payload>> {
  const refused = gpuOnly(prepared, 'raw export');
  if (refused) return refused;
  const { bytes, stats } = await exportRaw(await webgl(), prepared.spec);
  return { ...info(prepared, stats), base64: await bytesToBase64(bytes) };
}

async function channels(prepared: PreparedRender): Promise<RenderResult<Base64Payload>> {
  const refused = gpuOnly(prepared, 'channel export');
  if (refused) return refused;
  const { pixels, stats } = await (await webgl()).renderRaw(prepared.spec);
  return { ...info(prepared, stats), base64: await bytesToBase64(float32LE(pixels)) };
}

async function svg(prepared: PreparedRender): Promise<RenderResult<{ readonly svg: string }>> {
  if (prepared.spec.renderer !== 'canvas2d') {
    return {
      ok: false,
      error: `svg export is for line drawings; render method ${prepared.spec.method.id} renders pixels (use png)`,
    };
  }
  const module = await drawing();
  const start = performance.now();
  const text = module.renderDrawingSvg(prepared.spec);
  return { ...info(prepared, { ms: performance.now() - start, compileMs: 0, tiles: 1 }), svg: text };
}

// One GPU context serves every request, so requests run one after another.
let queue: Promise<unknown> = Promise.resolve();

function request<T>(run: (prepared: PreparedRender) => Promise<RenderResult<T>>) {
  return (doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<T>> => {
    const job = queue.then(async (): Promise<RenderResult<T>> => {
      let prepared = prepareRender(doc, opts);
      if (!prepared.ok) return prepared;
      if (awaitsDevice(prepared.spec)) {
        await webgl();
        prepared = prepareRender(doc, opts);
        if (!prepared.ok) return prepared;
      }
      try {
        return await run(prepared);
      } catch (error) {
        return { ok: false, error: error instanceof Error ? error.message : String(error) };
      }
    });
    queue = job.catch(() => undefined);
    return job;
  };
}

const api: ChaosRenderApi = {
  version: 1,
  png: request(png),
  pngTo: (doc, sink, opts) => request((prepared) => pngTo(prepared, sink))(doc, opts),
  raw: request(raw),
  rgba: request(rgba),
  channels: request(channels),
  svg: request(svg),
  // Its own GPU context and encoder, freed when the export ends.
  video: videoRequest,
  videoStatus,
  cancelVideo,
};

window.chaosRender = api;
document.documentElement.dataset.chaosRender = 'ready';
