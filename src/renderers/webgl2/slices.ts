import * as THREE from 'three';
import { throwIfAborted } from '../../core/work.ts';
import type { ShaderPart } from '../../plugins/types.ts';
import { assemble, type AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import type { LimitCensus } from '../../scene/iterationLimit.ts';
import type { OutputMode, SceneSpec } from '../../scene/sceneSpec.ts';
import { ContextLostError } from '../renderer.ts';
import type { TileRect } from '../tiles.ts';
import { passTarget, type PassHost } from './passes.ts';
import { MAX_SLICED_PIXELS } from '../../scene/limitRaise.ts';
import {
  keptSliceLength,
  SLICE_ALIGN,
  SLICED_LOOP,
  sliceableParts,
  sliceLength,
  stateKey,
  stateLimit,
} from '../slicePlan.ts';

export { keptSliceLength, MAX_SLICED_PIXELS, SLICE_ALIGN, sliceLength, stateLimit };

/**
 * Iteration slicing: a float32 escape-time frame whose tiles would cost more than a draw may take runs its
 * escape loop in slices of iterations, one draw each, every pixel's state (z, its count, the periodicity
 * check) kept in float targets between draws; a last draw per tile writes the scene's output from that
 * state. The state of the last frame stays, so the same view at a higher limit continues from it instead of
 * iterating every pixel again: its slices run to the limit rounded up to a slice end (`stateLimit`), the
 * output counting only the escapes up to the limit itself, so any limit can be continued. A census pass
 * (`census`) counts from the state the pixels at the limit and those proven bounded, which raising an auto
 * limit from the frame's own pixels needs (`scene/limitRaise.ts`).
 */

/** The census reads back one texel per block of this side (`slice/census`). */
const CENSUS_BLOCK = 16;
/** The uniforms the slice chunks read, set per draw. */
export const SLICE_UNIFORMS = [
  's_state0',
  's_state1',
  's_first',
  's_end',
  's_stateOffset',
  's_save',
] as const;

const CENSUS_PART: ShaderPart = { chunks: ['slice/census'], uniforms: {} };
const CENSUS_UNIFORMS = ['s_state0', 's_size', 's_limit'] as const;
const STATE_PART: ShaderPart = { chunks: ['slice/state'], uniforms: {} };
/** The escape loop's bounds from and into the state (`slice/resume`, `slice/keep`), the state as the output. */
const SAVE_PART: ShaderPart = {
  chunks: [],
  slots: { escape_enter: ['slice/resume'], escape_leave: ['slice/keep'], output: ['slice/save'] },
  uniforms: {},
};

/**
 * The program of a scene drawn in slices, or undefined where its escape loop cannot be cut (see
 * `sliceableParts`).
 */
export function slicedProgram(spec: SceneSpec, output: OutputMode): AssembledProgram | undefined {
  const parts = sliceableParts(spec, output);
  if (!parts) return undefined;
  const program = assemble(chunkLibraries.glsl, {
    language: 'glsl',
    parts: [STATE_PART, ...parts, SAVE_PART],
  });
  return program.chunks.includes(SLICED_LOOP) ? program : undefined;
}

interface FrameState {
  /** the view and size the state belongs to (everything but the limit) */
  readonly key: string;
  readonly targets: readonly [THREE.WebGLRenderTarget, THREE.WebGLRenderTarget];
  /** the target holding every pixel's latest state */
  current: 0 | 1;
  /** iterations every running pixel has done; undefined while a frame is under way */
  limit: number | undefined;
}

/** A sliced frame under way: what its draws need. */
export interface SlicedFrame {
  readonly material: THREE.RawShaderMaterial;
  /** the limit the frame continues from (0: from the start) */
  readonly from: number;
  /** iterations per draw */
  readonly length: number;
  /** whether a draw of the frame has run, so the next ones time the GPU */
  timed: boolean;
  /** every tile has been iterated (`Slicer.finish`): the state's current target holds the frame */
  finished: boolean;
}

/** Draws frames in slices for one renderer and keeps the last frame's state. */
export class Slicer {
  #state: FrameState | undefined;

  constructor(private readonly host: PassHost) {}

  /** Starts a frame of `spec` drawn with `program` (its `slicedProgram`), continuing the last one's state where it can. */
  begin(spec: SceneSpec, program: AssembledProgram, length: number): SlicedFrame {
    const key = stateKey(spec);
    const prior = this.#state;
    const from =
      prior && prior.key === key && prior.limit !== undefined && prior.limit <= stateLimit(spec)
        ? prior.limit
        : 0;
    if (!prior || prior.targets[0].width !== spec.width || prior.targets[0].height !== spec.height) {
      this.dispose();
      const target = () => passTarget(spec.width, spec.height, THREE.FloatType, 2);
      this.#state = { key, targets: [target(), target()], current: 0, limit: undefined };
    }
    const state = this.#state!;
    Object.assign(state, { key, limit: undefined });
    const material = this.host.passMaterial(program, SLICE_UNIFORMS);
    material.uniforms.u_imageSize!.value = new THREE.Vector2(spec.width, spec.height);
    return { material, from, length, timed: false, finished: false };
  }

  /**
   * Iterates one tile from the frame's start to the scene's `stateLimit`, a draw per slice, two in flight (the
   * GPU starts the next slice while the page learns the last one is done); the draws it took.
   */
  async iterate(
    spec: SceneSpec,
    frame: SlicedFrame,
    tile: TileRect,
    signal: AbortSignal | undefined,
  ): Promise<number> {
    let draws = 0;
    const state = this.#state!;
    const { uniforms } = frame.material;
    let read = state.current;
    const top = stateLimit(spec);
    let inFlight: { done: Promise<void>; cost: number; queued: number } | undefined;
    let lastDone = performance.now();
    // a slice's time runs from when the GPU could start it (queued, or the one before it done) to its fence
    const settle = async (slice: NonNullable<typeof inFlight>): Promise<void> => {
      await slice.done;
      const now = performance.now();
      // the program links on its first draw: that one times the compiler, not the GPU
      if (frame.timed) this.host.pace.record(slice.cost, now - Math.max(lastDone, slice.queued));
      frame.timed = true;
      lastDone = now;
    };
    try {
      for (let first = frame.from; first < top; first += frame.length) {
        throwIfAborted(signal);
        // a lost context passes every fence at once: the slices left would spin without drawing
        if (this.host.contextLost) throw new ContextLostError();
        const end = Math.min(first + frame.length, top);
        uniforms.s_first!.value = first;
        uniforms.s_end!.value = end;
        uniforms.s_save!.value = 1;
        uniforms.s_stateOffset!.value = new THREE.Vector2(0, 0);
        uniforms.s_state0!.value = state.targets[read].textures[0];
        uniforms.s_state1!.value = state.targets[read].textures[1];
        uniforms.u_tileOrigin!.value = new THREE.Vector2(0, 0);
        const write = read === 0 ? 1 : 0;
        this.host.drawPass(frame.material, state.targets[write], fullFrame(spec), tile);
        const cost = tile.width * tile.height * (end - first);
        // `finish` places its fence at once, behind this slice
        const slice = { done: this.host.finish(), cost, queued: performance.now() };
        if (inFlight) await settle(inFlight);
        inFlight = slice;
        read = write;
        draws++;
      }
      if (inFlight) await settle(inFlight);
      inFlight = undefined;
    } finally {
      // an aborted tile leaves no slice queued in front of the next frame
      if (inFlight) await inFlight.done.catch(() => undefined);
    }
    return draws;
  }

  /** Sets `frame`'s material to write the output from the state (after every tile was iterated, or per tile). */
  outputUniforms(spec: SceneSpec, frame: SlicedFrame, origin: TileRect | undefined): void {
    const state = this.#state!;
    const { uniforms } = frame.material;
    const read = frame.finished ? state.current : this.#finalTarget(spec, frame);
    uniforms.s_first!.value = stateLimit(spec);
    uniforms.s_end!.value = stateLimit(spec);
    uniforms.s_save!.value = 0;
    uniforms.s_state0!.value = state.targets[read].textures[0];
    uniforms.s_state1!.value = state.targets[read].textures[1];
    const offset = origin ? new THREE.Vector2(origin.x, origin.y) : new THREE.Vector2(0, 0);
    uniforms.s_stateOffset!.value = offset;
    uniforms.u_tileOrigin!.value = offset.clone();
  }

  /** Every tile has been iterated: the state now stands at the scene's `stateLimit`. */
  finish(spec: SceneSpec, frame: SlicedFrame): void {
    const state = this.#state!;
    state.current = this.#finalTarget(spec, frame);
    state.limit = stateLimit(spec);
    frame.finished = true;
  }

  /**
   * The census of the finished frame of `spec` (after `finish`): every pixel, those running at its limit
   * (not proven bounded) and those proven bounded; one draw and a readback of one texel per 16×16 block.
   */
  async census(spec: SceneSpec): Promise<LimitCensus> {
    const state = this.#state!;
    const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: [CENSUS_PART] });
    const material = this.host.passMaterial(program, CENSUS_UNIFORMS);
    const width = Math.ceil(spec.width / CENSUS_BLOCK);
    const height = Math.ceil(spec.height / CENSUS_BLOCK);
    const target = passTarget(width, height, THREE.FloatType);
    try {
      material.uniforms.s_state0!.value = state.targets[state.current].textures[0];
      material.uniforms.s_size!.value = new THREE.Vector2(spec.width, spec.height);
      material.uniforms.s_limit!.value = spec.iterations;
      material.uniforms.u_imageSize!.value = new THREE.Vector2(width, height);
      this.host.drawPass(material, target, { x: 0, y: 0, width, height });
      await this.host.finish();
      if (this.host.contextLost) throw new ContextLostError();
      const blocks = new Float32Array(width * height * 4);
      this.host.three.readRenderTargetPixels(target, 0, 0, width, height, blocks);
      let atLimit = 0;
      let proven = 0;
      for (let k = 0; k < width * height; k++) {
        atLimit += blocks[4 * k]!;
        proven += blocks[4 * k + 1]!;
      }
      return { points: spec.width * spec.height, proven, atLimit };
    } finally {
      this.host.three.setRenderTarget(null);
      target.dispose();
    }
  }

  /** Each tile takes the same slices, so all of them end in the same target. */
  #finalTarget(spec: SceneSpec, frame: SlicedFrame): 0 | 1 {
    const slices = Math.ceil((stateLimit(spec) - frame.from) / frame.length);
    return (slices % 2 === 0 ? this.#state!.current : 1 - this.#state!.current) as 0 | 1;
  }

  /** Forgets the state (a lost context, a frame that did not finish). */
  forget(): void {
    if (this.#state) this.#state.limit = undefined;
  }

  dispose(): void {
    for (const target of this.#state?.targets ?? []) target.dispose();
    this.#state = undefined;
  }
}

function fullFrame(spec: SceneSpec): TileRect {
  return { x: 0, y: 0, width: spec.width, height: spec.height };
}
