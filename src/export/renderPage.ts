import { yieldToBrowser } from '../core/work.ts';
import { df64Verdict, measuredAuto } from '../renderers/autoChoice.ts';
import { autoMayPick, df64CheckWanted, offscreenDispatcher } from '../renderers/dispatch.ts';
import { describeRenderFailure } from '../renderers/failure.ts';
import type { RenderOptions, RenderStats } from '../renderers/renderer.ts';
import { awaitsDevice, keyframeScene, type SceneSpec } from '../scene/sceneSpec.ts';
import { censusSize, frameRaise, MAX_SLICED_PIXELS } from '../scene/limitRaise.ts';
import { resolveLimit } from '../scene/resolveLimit.ts';
import { limitReport, type IterationChoice } from '../scene/iterationLimit.ts';
import { blobToBase64, bytesToBase64 } from './base64.ts';
import { prepareRender, type PreparedRender } from './prepare.ts';
import { exportRaw, float32LE } from './raw.ts';
import { cancelVideo, videoRequest, videoStatus } from './video/videoRequest.ts';
import type {
  Base64Payload,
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

// a renderer whose context was lost and not restored is replaced by a new one (and context) on the next request
const dispatcher = offscreenDispatcher({ replaceLost: true });

/** A prepared render whose auto limit was raised on a smaller frame of its view (`censusSize`) beforehand. */
type PageRender = PreparedRender & { readonly decided?: CensusLimit };

interface CensusLimit {
  readonly limit: IterationChoice;
  readonly raisedFrom?: number;
  readonly decidedAt: { readonly width: number; readonly height: number };
}

function info(prepared: PageRender, stats: RenderStats): RenderInfo {
  const deep = stats.deep;
  return {
    ...(deep
      ? {
          corrected: deep.corrected,
          deep: {
            referenceMs: deep.referenceMs,
            referenceLength: deep.referenceLength,
            blaMs: deep.blaMs,
            blaLevels: deep.blaLevels,
            iterateMs: deep.iterateMs,
            correctMs: deep.correctMs,
            colorMs: deep.colorMs,
            readbackMs: deep.readbackMs,
            backwardMax: deep.backwardMax,
          },
        }
      : {}),
    ok: true,
    width: prepared.spec.width,
    height: prepared.spec.height,
    renderMs: stats.ms,
    compileMs: stats.compileMs,
    tiles: stats.tiles,
    ...(stats.continuedFrom !== undefined ? { continuedFrom: stats.continuedFrom } : {}),
    ...(stats.resumedPixels !== undefined ? { resumedPixels: stats.resumedPixels } : {}),
    backend: prepared.backend,
    ...(prepared.backendReason ? { backendReason: prepared.backendReason } : {}),
    precision: prepared.spec.precision,
    renderer: prepared.spec.renderer,
    notices: prepared.notices,
    ...limitInfo(prepared.spec, stats, prepared.decided),
  };
}

/** The limit the frame ended at with its own pixels' census where the backend told it, else the probe's. */
function limitInfo(spec: SceneSpec, stats: RenderStats, decided?: CensusLimit): Pick<RenderInfo, 'limit'> {
  if (decided) {
    const raised = decided.raisedFrom !== undefined ? { raisedFrom: decided.raisedFrom } : {};
    return { limit: { ...limitReport(decided.limit), ...raised, decidedAt: decided.decidedAt } };
  }
  const choice = stats.limit ?? spec.limit;
  if (!choice) return {};
  const raised = stats.raisedFrom !== undefined ? { raisedFrom: stats.raisedFrom } : {};
  return { limit: { ...limitReport(choice), ...raised } };
}

/**
 * What every render of the page passes: the forced slice length of a test, and for an auto limit its raise
 * from the frame's own pixels (a fixed limit is never raised: its frames draw as they always did).
 */
function renderOptions(prepared: PageRender): RenderOptions {
  const raise = prepared.decided ? undefined : frameRaise(prepared.spec);
  return {
    ...(prepared.sliceIterations !== undefined ? { sliceIterations: prepared.sliceIterations } : {}),
    ...(raise ? { raise } : {}),
  };
}

function gpuOnly(prepared: PreparedRender, what: string): RenderFailure | undefined {
  if (prepared.spec.renderer === 'webgl2') return undefined;
  return {
    ok: false,
    error: `${what} needs an escape-time scene; render method ${prepared.spec.method.id} draws lines (use png or svg)`,
  };
}

async function png(prepared: PageRender): Promise<RenderResult<Base64Payload>> {
  const { renderPng } = await import('./png.ts');
  const { blob, stats } = await renderPng(await dispatcher.renderer(prepared.backend), prepared.spec, {
    ...renderOptions(prepared),
    pause: yieldToBrowser,
  });
  return { ...info(prepared, stats), base64: await blobToBase64(blob) };
}

/** The PNG's bytes, base64 in pieces of this size, to the page's function `sink` (a streaming export). */
const SINK_BYTES = 4 << 20;

type Sink = (base64: string) => Promise<unknown>;

async function pngTo(
  prepared: PageRender,
  sinkName: string,
): Promise<RenderResult<{ readonly bytes: number }>> {
  const sink = (window as unknown as Record<string, unknown>)[sinkName];
  if (typeof sink !== 'function') return { ok: false, error: `sink: the page has no function ${sinkName}` };
  let bytes = 0;
  const send = async (piece: Uint8Array) => {
    bytes += piece.length;
    await (sink as Sink)(await bytesToBase64(piece));
  };
  const { renderPngStream } = await import('./png.ts');
  const stats = await renderPngStream(await dispatcher.renderer(prepared.backend), prepared.spec, send, {
    ...renderOptions(prepared),
    chunkBytes: SINK_BYTES,
    pause: yieldToBrowser,
  });
  return { ...info(prepared, stats), bytes };
}

async function rgba(prepared: PageRender): Promise<RenderResult<Base64Payload>> {
  const { pixels, stats } = await (
    await dispatcher.renderer(prepared.backend)
  ).renderPixels(prepared.spec, renderOptions(prepared));
  return { ...info(prepared, stats), base64: await bytesToBase64(pixels!) };
}

async function raw(prepared: PageRender): Promise<RenderResult<Base64Payload>> {
  const refused = gpuOnly(prepared, 'raw export');
  if (refused) return refused;
  const renderer = await dispatcher.renderer(prepared.backend);
  const options = renderOptions(prepared);
  const { bytes, stats } = await exportRaw(
    { renderRaw: (spec: SceneSpec) => renderer.renderRaw(spec, options) },
    prepared.spec,
  );
  return { ...info(prepared, stats), base64: await bytesToBase64(bytes) };
}

async function channels(prepared: PageRender): Promise<RenderResult<Base64Payload>> {
  const refused = gpuOnly(prepared, 'channel export');
  if (refused) return refused;
  const { pixels, stats } = await (
    await dispatcher.renderer(prepared.backend)
  ).renderRaw(prepared.spec, renderOptions(prepared));
  return { ...info(prepared, stats), base64: await bytesToBase64(float32LE(pixels)) };
}

async function svg(prepared: PageRender): Promise<RenderResult<{ readonly svg: string }>> {
  const renderer = await dispatcher.renderer(prepared.backend);
  if (!renderer.renderSvg) {
    return {
      ok: false,
      error: `svg export is for line drawings; render method ${prepared.spec.method.id} renders pixels (use png)`,
    };
  }
  const start = performance.now();
  const text = renderer.renderSvg(prepared.spec);
  return { ...info(prepared, { ms: performance.now() - start, compileMs: 0, tiles: 1 }), svg: text };
}

// One GPU context serves every request, so requests run one after another.
let queue: Promise<unknown> = Promise.resolve();

/**
 * The auto limit of a frame too large to continue its pixels (`censusSize`), raised on the same view at the
 * census size; undefined for the others, which raise their own limit as they draw.
 */
async function censusLimit(prepared: PageRender): Promise<CensusLimit | undefined> {
  const { spec } = prepared;
  // a frame the backends keep the state of raises its own limit, continuing the pixels at it
  if (spec.width * spec.height <= MAX_SLICED_PIXELS) return undefined;
  if (spec.deep || spec.renderer !== 'webgl2' || spec.limit?.mode !== 'auto') return undefined;
  const size = censusSize(spec.width, spec.height);
  const small = keyframeScene(spec.keyframe, size, spec.device, spec.viewLevels, spec.limit);
  const raise = frameRaise(small);
  const renderer = await dispatcher.renderer(prepared.backend);
  const { stats } = await renderer.renderRaw(small, {
    ...(prepared.sliceIterations !== undefined ? { sliceIterations: prepared.sliceIterations } : {}),
    ...(raise ? { raise } : {}),
  });
  if (!stats.limit) return undefined;
  const raised = stats.raisedFrom !== undefined ? { raisedFrom: stats.raisedFrom } : {};
  return { limit: stats.limit, ...raised, decidedAt: size };
}

function request<T>(run: (prepared: PageRender) => Promise<RenderResult<T>>) {
  return (doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<T>> => {
    const job = queue.then(async (): Promise<RenderResult<T>> => {
      let prepared = prepareRender(doc, opts, dispatcher.device);
      if (!prepared.ok) return prepared;
      // measured at the first request that could draw with WebGPU
      const auto = autoMayPick(prepared.doc.settings.backend, prepared.spec)
        ? await measuredAuto()
        : undefined;
      if (auto) {
        prepared = prepareRender(doc, opts, dispatcher.device, undefined, auto);
        if (!prepared.ok) return prepared;
      }
      // a deep view's limit is chosen in a worker: the page stays responsive meanwhile
      const { keyframe, width, height } = prepared.spec;
      let limit: IterationChoice | undefined;
      try {
        limit = await resolveLimit(keyframe, { width, height });
      } catch (error) {
        console.error('render failed', error);
        return { ok: false, error: describeRenderFailure(error, prepared.spec) };
      }
      if (limit) {
        prepared = prepareRender(doc, opts, dispatcher.device, limit, auto);
        if (!prepared.ok) return prepared;
      }
      let device = dispatcher.device;
      if (awaitsDevice(prepared.spec)) {
        ({ device } = await dispatcher.renderer(prepared.backend));
        prepared = prepareRender(doc, opts, device, limit, auto);
        if (!prepared.ok) return prepared;
      }
      // a df64 view for WebGPU: the adapter's self-test decides (run at the first such request)
      const df64 = df64CheckWanted(prepared.doc.settings.backend, prepared.spec, auto)
        ? await df64Verdict()
        : undefined;
      if (df64) {
        prepared = prepareRender(doc, opts, device, limit, auto, df64);
        if (!prepared.ok) return prepared;
      }
      try {
        const census = await censusLimit(prepared);
        if (census) {
          const decided = prepareRender(doc, opts, device, census.limit, auto, df64);
          if (!decided.ok) return decided;
          return await run({ ...decided, decided: census });
        }
        return await run(prepared);
      } catch (error) {
        // the error's own text is for the console; the caller's user reads what failed and what to do
        console.error('render failed', error);
        return { ok: false, error: describeRenderFailure(error, prepared.spec) };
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
