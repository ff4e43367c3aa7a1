import * as THREE from 'three';
import { RenderAborted, throwIfAborted } from '../../core/work.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import type { AccumulateOptions } from '../renderer.ts';
import { CostMap, costTiles, type CostTileOptions } from '../costTiles.ts';
import { PresentCadence, TILE_TARGET_MS } from '../tilePace.ts';
import { DEFAULT_TILE_BUDGET, MIN_TILE_PIXELS, type TileRect } from '../tiles.ts';
import { fencePassed } from './fullScreen.ts';
import { fitCanvas, passTarget, type PassHost } from './passes.ts';
import { sceneProgram } from './sceneProgram.ts';
import { jitteredScene, sampleJitter } from '../sampleJitter.ts';

/**
 * Progressive anti-aliasing for ray-marched scenes: the first sample is the pixel centre (the fast preview
 * while the camera moves), then jittered samples (R2 low-discrepancy sequence) are averaged on the GPU in
 * float targets, running mean mix(mean, sample, 1/(k+1)). Each sample is drawn in the 2D renders' tiles, sized
 * by the scene's worst-case pixel cost against the same budget, so no draw runs long enough to trip a GPU
 * watchdog; each tile is blended as it lands and the canvas shows the finished tiles at the presentation
 * cadence (`PresentCadence`) and at the end of every sample, and the loop waits for the GPU (giving the page
 * its turn) after every tile, so the page paints and answers throughout and a cancel (the view moved) takes
 * effect after at most one tile, never leaving queued work in front of the next preview.
 */

const VERTEX = `in vec2 position;
out vec2 v_uv;
void main() { v_uv = 0.5 * position + 0.5; gl_Position = vec4(position, 0.0, 1.0); }
`;

const BLEND = `precision highp float;
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_mean;
uniform sampler2D u_sample;
uniform float u_weight;
void main() {
  vec4 next = texture(u_sample, v_uv);
  // The first sample replaces the mean outright: a reused target may hold anything, and NaN·0 is NaN.
  fragColor = u_weight >= 1.0 ? next : mix(texture(u_mean, v_uv), next, u_weight);
}
`;

const COPY = `precision highp float;
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_image;
void main() { fragColor = vec4(texture(u_image, v_uv).rgb, 1.0); }
`;

/**
 * How each sample is cut into tiles (`costTiles`): a tile should take the pace's target time, never holds
 * more pixels than the watchdog budget allows at the worst case, and a rect not yet timed is taken at its
 * worst-case cost at the GPU's measured speed (`budget`: pixel-iterations per tile of the target time).
 */
export function samplePlan(spec: SceneSpec, budget: number): CostTileOptions {
  return {
    targetMs: TILE_TARGET_MS,
    maxPixels: Math.max(MIN_TILE_PIXELS, Math.floor(DEFAULT_TILE_BUDGET / spec.pixelCost)),
    unseen: (spec.pixelCost * TILE_TARGET_MS) / budget,
  };
}

/** A tile whose draws are queued: its fence, and what to report once it passes. */
interface QueuedTile {
  readonly fence: WebGLSync | null;
  /** undefined: a presentation queued on its own, at the end of a sample */
  readonly tile: TileRect | undefined;
  readonly queued: number;
  readonly sample: number;
  /** pixels of its sample on the canvas once it is done, when its draws showed them */
  readonly shown: number | undefined;
  /** a presentation fell in its time, which therefore times no pixels */
  readonly spans: boolean;
  lastOfSample: boolean;
}

/** How many queued tiles a presentation's cost falls in: the one that shows it and the one after. */
const PRESENT_SPAN = 2;

export class Accumulator {
  readonly #gl: PassHost;
  readonly #blend: THREE.RawShaderMaterial;
  readonly #copy: THREE.RawShaderMaterial;
  #targets: THREE.WebGLRenderTarget[] = [];

  constructor(gl: PassHost) {
    this.#gl = gl;
    const material = (fragmentShader: string, uniforms: Record<string, THREE.IUniform>) =>
      new THREE.RawShaderMaterial({
        glslVersion: THREE.GLSL3,
        vertexShader: VERTEX,
        fragmentShader,
        uniforms,
        depthTest: false,
        depthWrite: false,
      });
    this.#blend = material(BLEND, {
      u_mean: { value: null },
      u_sample: { value: null },
      u_weight: { value: 1 },
    });
    this.#copy = material(COPY, { u_image: { value: null } });
  }

  /** Renders `samples` jittered passes of the scene into the canvas, showing the running mean. */
  async render(spec: SceneSpec, opts: AccumulateOptions): Promise<number> {
    const [sample, meanA, meanB] = this.#ensureTargets(spec.width, spec.height);
    let mean = meanA!;
    let spare = meanB!;
    fitCanvas(this.#gl.three, spec.width, spec.height);
    await this.#gl.precompile(spec);
    const gl = this.#gl.three.getContext() as WebGL2RenderingContext;
    const costs = new CostMap(spec.width, spec.height);
    const plan = samplePlan(spec, opts.tileBudget ?? this.#gl.pace.budget());
    const total = spec.width * spec.height;
    const queue: QueuedTile[] = [];
    const cadence = new PresentCadence();
    let lastDone = performance.now();
    // the tiles found done within the last interval timed, and that interval
    let group: { tiles: TileRect[]; ms: number } | undefined;
    // A tile's time runs from when the GPU could start it (queued, or the one before it done) to its fence.
    // The browser reports fences between tasks, often several at once: a tile found done at once finished
    // inside the interval timed before it, so the tiles of one interval share its cost per pixel. A tile a
    // presentation fell in times the presentation: its excess over the prediction is the cadence's measure.
    const settle = async (done: QueuedTile): Promise<void> => {
      const at = done.fence && !gl.isContextLost() ? gl.clientWaitSync(done.fence, 0, 0) : gl.TIMEOUT_EXPIRED;
      await fencePassed(gl, done.fence);
      if (done.fence) gl.deleteSync(done.fence);
      const now = performance.now();
      if (!done.tile) lastDone = now;
      else if (at !== gl.TIMEOUT_EXPIRED && group) group.tiles.push(done.tile);
      else {
        group = { tiles: [done.tile], ms: now - Math.max(lastDone, done.queued) };
        lastDone = now;
        if (done.spans) {
          cadence.record(group.ms - costs.fixedMs - costs.predict(done.tile, Number.NaN));
          group = undefined;
        } else this.#gl.pace.record(area(done.tile) * spec.pixelCost, group.ms);
      }
      if (group && done.tile && !done.spans) {
        const perPixel = group.ms / group.tiles.reduce((sum, tile) => sum + area(tile), 0);
        for (const tile of group.tiles) costs.record(tile, perPixel * area(tile));
      }
      if (this.#gl.contextLost) throw new RenderAborted();
      if (done.shown !== undefined) opts.onTile?.(done.shown, total);
      if (done.lastOfSample) {
        // a User Timing entry per sample shown: how many tiles it took, and the largest's pixels
        const detail = { sample: done.sample, ...tilesOf[done.sample] };
        performance.mark('chaos:sample', { detail });
        opts.onSample?.(done.sample + 1);
      }
    };
    const queueFence = (entry: Omit<QueuedTile, 'fence' | 'queued' | 'lastOfSample'>): QueuedTile => {
      const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
      gl.flush();
      const queued = { ...entry, fence, queued: performance.now(), lastOfSample: false };
      queue.push(queued);
      return queued;
    };
    // the finished tiles of the sample being drawn not yet on the canvas, and how many tiles still to queue
    // a presentation's cost falls in
    let unshown: TileRect[] = [];
    let spanning = 0;
    const tilesOf: { tiles: number; largest: number }[] = [];
    const present = (): void => {
      this.#copy.uniforms.u_image!.value = spare.texture;
      for (const tile of unshown) this.#pass(this.#copy, null, spec, tile);
      unshown = [];
      cadence.presented(performance.now());
      spanning = PRESENT_SPAN;
    };
    try {
      for (let k = 0; k < opts.samples; k++) {
        const program = sceneProgram(jitteredScene(spec, sampleJitter(k)), 'color');
        // The new mean is written tile by tile into `spare` (the old one is read whole from `mean`), and the
        // canvas shows the finished tiles of it: old mean elsewhere, so the picture never goes back a sample.
        let pixels = 0;
        for (const tile of costTiles(costs, plan)) {
          throwIfAborted(opts.signal);
          this.#gl.drawScene(spec, program, sample!, tile);
          this.#blend.uniforms.u_mean!.value = mean.texture;
          this.#blend.uniforms.u_sample!.value = sample!.texture;
          this.#blend.uniforms.u_weight!.value = 1 / (k + 1);
          this.#pass(this.#blend, spare, spec, tile);
          pixels += area(tile);
          unshown.push(tile);
          const count = (tilesOf[k] ??= { tiles: 0, largest: 0 });
          count.tiles++;
          count.largest = Math.max(count.largest, area(tile));
          const shows = cadence.due(performance.now());
          if (shows) present();
          queueFence({ tile, sample: k, shown: shows ? pixels : undefined, spans: spanning > 0 });
          spanning = Math.max(0, spanning - 1);
          // Two tiles in flight: the GPU starts the next while the page learns the last one is done, and
          // the page's own frame waits behind at most two tiles of the target time.
          if (queue.length > 1) await settle(queue.shift()!);
        }
        // every sample is shown whole as it lands
        present();
        queueFence({ tile: undefined, sample: k, shown: pixels, spans: true }).lastOfSample = true;
        if (queue.length > 1) await settle(queue.shift()!);
        [mean, spare] = [spare, mean];
      }
      while (queue.length) await settle(queue.shift()!);
    } finally {
      // a cancelled render leaves no queued work in front of the next preview
      for (const queued of queue) {
        await fencePassed(gl, queued.fence);
        if (queued.fence) gl.deleteSync(queued.fence);
      }
    }
    return opts.samples;
  }

  #pass(
    material: THREE.RawShaderMaterial,
    target: THREE.WebGLRenderTarget | null,
    spec: SceneSpec,
    tile: TileRect,
  ): void {
    this.#gl.drawPass(material, target, { x: 0, y: 0, width: spec.width, height: spec.height }, tile);
  }

  #ensureTargets(width: number, height: number): THREE.WebGLRenderTarget[] {
    const current = this.#targets[0];
    if (!current || current.width !== width || current.height !== height) {
      for (const t of this.#targets) t.dispose();
      const make = () => passTarget(width, height, THREE.FloatType);
      this.#targets = [make(), make(), make()];
    }
    return this.#targets;
  }

  dispose(): void {
    for (const t of this.#targets) t.dispose();
    this.#blend.dispose();
    this.#copy.dispose();
  }
}

const area = (tile: TileRect): number => tile.width * tile.height;
