import { RenderAborted, throwIfAborted } from '../../core/work.ts';
import { viewBlaSliced, type BlaPair, type ViewBla } from '../bla/linearBla.ts';
import { correctUnreliable } from '../correction/mirror.ts';
import { computeReferenceOrbit, startOrbitWorker } from '../orbit/orbitClient.ts';
import type { ReferenceOrbit } from '../orbit/referenceOrbit.ts';
import { COARSE_STEPS, gridFill, type CoarseImage } from './coarseImage.ts';
import type { DeepPlan } from './plan.ts';
import type { DoubleDeltaState, RaiseState } from './doubleDeltas.ts';
import { decimalToFixed, fixedToNumber } from '../numbers/bigFixed.ts';
import type { MapKept } from '../maps/mapKept.ts';
import {
  maxOffsetLog2,
  pixelGeometry,
  type DeepReference,
  type DeepView,
  type PixelGeometry,
} from './view.ts';

/**
 * A perturbation frame from plan to corrected channels, whatever the backend: reference orbit (worker) →
 * BLA tables (in slices) → the deltas, by the GPU backend's `DeltaPasses` or by the CPU's worker pool
 * (double deltas) → correction of the pixels flagged unreliable → the frame's stats. The backend only
 * iterates float32 deltas and colors the channels.
 */
export interface DeepFrame {
  readonly plan: DeepPlan;
  readonly width: number;
  readonly height: number;
  /** the coloring reads the orbit-trap channel */
  readonly keepTrap: boolean;
}

/** The measured error and cost of a perturbation frame, carried in its render result. */
export interface DeepStats {
  readonly precision: 'perturbation' | 'perturbation-f64';
  /** pixels recomputed with double deltas */
  readonly corrected: number;
  readonly correctedRate: number;
  /** the largest backward error of the final counts, in pixels */
  readonly backwardMax: number;
  /** BLA levels of the main orbit (0: none valid at this view) */
  readonly blaLevels: number;
  readonly blaMs: number;
  readonly referenceMs: number;
  readonly referenceLength: number;
  /** the delta iteration itself (GPU passes or the worker pool), read-backs left out */
  readonly iterateMs: number;
  readonly correctMs: number;
  /** the coloring pass over the corrected channels (0 for a raw render) */
  readonly colorMs: number;
  /** GPU read-backs: the passes' channels and the colored image */
  readonly readbackMs: number;
  /** pixels a raise of the limit iterated again (`DeepOptions.raiseLimit`; absent: no raise) */
  readonly reiterated?: number;
  /** of those, pixels resumed from where the lower limit left them rather than from their start */
  readonly resumed?: number;
}

/**
 * How a frame's pixels end at its limit, in the shape of `LimitCensus` (`scene/iterationLimit.ts`, which
 * precision/ does not import): the pixels still running, and those proven bounded where the frame checks
 * for attracting cycles (double deltas at views doubles resolve); elsewhere perturbation proves no pixel
 * bounded, and says so.
 */
export interface PixelCensus {
  readonly points: number;
  readonly proven: number;
  readonly atLimit: number;
  readonly provesNone?: true;
}

/** A raised limit of the same view: its plan and the backend's delta passes for its program. */
export interface DeepRaised {
  readonly plan: DeepPlan;
  readonly gpu: DeltaPasses;
}

export interface DeepOptions {
  readonly signal?: AbortSignal;
  readonly onProgress?: (done: number, total: number) => void;
  /**
   * A frame shown as it fills in: double deltas then run in coarse-to-fine passes (`coarsePasses.ts`), each
   * pass announced and its image so far handed over; the finished channels are the same.
   */
  readonly onPass?: (pass: number, passes: number) => void;
  readonly onCoarse?: (image: CoarseImage) => void;
  /**
   * Raises the limit from the finished channels' census: a plan returned (the same view, a higher limit)
   * continues the frame, until undefined. Double deltas iterate again only the pixels whose reach the
   * new limit attains (`RowsJob.reach`), from their checkpoints where those serve (`RowsJob.horizon`);
   * float32 deltas and map frames only the pixels their kept states continue (`KeptDeltas`, `MapKept`).
   * Either way the channels are those of a frame computed at the final limit from the start.
   */
  readonly raiseLimit?: (census: PixelCensus) => DeepRaised | undefined;
}

/** The GPU's part: float32 (plain or extended-exponent) deltas over the whole image. */
export interface DeltaPasses {
  /**
   * The backend whose passes these are: two backends' float32 deltas may differ in their last bits (and in
   * which pixels they flag), so channels one computed are never handed to the other's frame.
   */
  readonly backend: string;
  /**
   * `keep`: the frame's limit may be raised, so the passes keep what a raise continues from (`kept` in the
   * result, where the device can keep it), and with `from` continue a lower limit's frame of the same view.
   */
  iterate(
    frame: DeepFrame,
    orbit: ReferenceOrbit,
    tables: ViewBla,
    opts: DeepOptions,
    keep?: DeltaKeep,
  ): Promise<DeltaPassResult>;
}

/** `DeltaPasses.iterate`'s `keep`: keep what a raise continues, and continue `from` a lower limit's frame. */
export interface DeltaKeep {
  readonly from?: KeptDeltas;
}

/**
 * What float32 delta passes keep for a raise of their frame's limit. A pixel's path at any higher limit is
 * its path at this one up to the first BLA skip this limit refused (`deep/perturbation`'s checkpoint), so a
 * raise iterates again only the pixels with such a checkpoint or still at the limit, from that state; the
 * rest end alike at every higher limit.
 */
export interface KeptDeltas {
  /** the limit the passes ran to */
  readonly limit: number;
  /** [count, class, nu, trap] rows from the top, as the passes left them (before any correction) */
  readonly channels: Float32Array;
  /** per pixel its entry in `states`, or −1 (none: it ends alike at every higher limit) */
  readonly entry: Int32Array;
  /** per entry the passes' three states (`KEPT_ENTRY` numbers) to continue from: the checkpoint, or the state at the limit */
  readonly states: Float32Array;
}

/** Numbers of a `KeptDeltas` entry: three vec4 states. */
export const KEPT_ENTRY = 12;

export interface DeltaPassResult {
  /** [count, class, nu, trap] rows from the top; class + 2 marks a pixel the CPU must recompute */
  readonly pixels: Float32Array;
  readonly flagged: number;
  /** the largest backward error (pixels) of the counts not flagged */
  readonly backwardMax: number;
  readonly draws: number;
  readonly compileMs: number;
  /** of the passes' time, the read-backs of their channels */
  readonly readbackMs: number;
  /** what a raise of the limit continues from, where `keep` asked and the device keeps it */
  readonly kept?: KeptDeltas;
}

export interface DeepChannels {
  /** [count, class, nu, trap] rows from the top, corrected */
  readonly pixels: Float32Array;
  /** the plan the channels are of: the frame's, or the last raise's */
  readonly plan: DeepPlan;
  readonly census: PixelCensus;
  /** the limit a raised frame started at */
  readonly raisedFrom?: number;
  readonly orbit: ReferenceOrbit;
  readonly stats: DeepStats;
  readonly ms: number;
  readonly compileMs: number;
  readonly draws: number;
}

function viewOf(frame: DeepFrame): DeepView {
  const { plan } = frame;
  return {
    center: plan.center,
    scale: plan.scale,
    rotation: plan.rotation,
    width: frame.width,
    height: frame.height,
  };
}

/** A rejection handler: a cancelled step's AbortError, whatever threw it, becomes the render's. */
function abortedAs(signal: AbortSignal | undefined): (error: unknown) => never {
  return (error) => {
    if (signal?.aborted) throw new RenderAborted();
    throw error;
  };
}

/**
 * The last frame's channels by what they depend on (plan, size, trap channel): a frame that differs only in
 * its coloring recolors them without iterating. Callers only read the channels.
 */
let last: Cached | undefined;

interface Cached {
  /** the key of the frame asked for, and of the plan its channels are of (the last raise's) */
  readonly start: string;
  readonly final: string;
  readonly channels: DeepChannels;
  /** the raise's steps: each census handed over and the limit it answered (undefined: done) */
  readonly steps: readonly RaiseStep[];
  /** false: computed without a raise, whose steps are then unknown */
  readonly raised: boolean;
  readonly resume?: Resume;
  readonly kept?: KeptFrame;
  readonly mapKept?: MapKept;
}

interface RaiseStep {
  readonly census: PixelCensus;
  /** the answer, and its plan as a key */
  readonly raised: DeepRaised | undefined;
  readonly plan: string | undefined;
}

function step(census: PixelCensus, raised: DeepRaised | undefined): RaiseStep {
  return { census, raised, plan: raised ? JSON.stringify(raised.plan) : undefined };
}

/** What a double-delta frame continues from at a higher limit: its reference and kept state. */
interface Resume {
  readonly ref: DeepReference;
  readonly bits: number;
  readonly orbit: ReferenceOrbit;
  readonly state: DoubleDeltaState;
}

interface Computed {
  readonly channels: DeepChannels;
  readonly resume?: Resume;
  readonly kept?: KeptFrame;
  readonly mapKept?: MapKept;
}

/** What a float32-delta frame continues from at a higher limit: its orbit and the passes' kept states. */
interface KeptFrame {
  readonly orbit: ReferenceOrbit;
  readonly deltas: KeptDeltas;
  /** the backend whose passes kept them (`DeltaPasses.backend`) */
  readonly backend: string;
}

/**
 * What a frame's channels depend on: plan, size, trap channel, and for float32 deltas the backend that
 * iterated them. Double deltas and map frames are computed on the CPU alike for every backend.
 */
function frameKey(frame: DeepFrame, gpu: DeltaPasses): string {
  const { plan } = frame;
  const backend = plan.deltas === 'double' || plan.steps ? undefined : gpu.backend;
  return JSON.stringify([plan, frame.width, frame.height, frame.keepTrap, backend]);
}

/** Channels handed out again: nothing was computed for them. */
function again(channels: DeepChannels): DeepChannels {
  const { stats } = channels;
  return {
    ...channels,
    ms: 0,
    compileMs: 0,
    stats: { ...stats, referenceMs: 0, blaMs: 0, iterateMs: 0, correctMs: 0, readbackMs: 0 },
  };
}

/**
 * The reference of the last double-delta frame: its point, the precision and result of its orbit, the
 * |δc| its tables serve and the tables. A later view with the same map whose pixels all lie within that
 * |δc| of the point (a pan by up to a screen's diagonal, a zoom in by 2×) is iterated against them.
 */
interface Reference extends DeepReference {
  /** what an orbit depends on besides its point */
  readonly key: string;
  readonly bits: number;
  orbit?: ReferenceOrbit;
  tables?: ViewBla;
}
let reference: Reference | undefined;

/**
 * A fresh reference's tables serve |δc| up to this many half diagonals of its image: the skips are a little
 * shorter (the radii shrink with |B|·|δc|), and a pan by up to a diagonal still finds them valid.
 */
const REFERENCE_REACH = 3;
/**
 * A view reuses a reference whose reach is at most 2^this its own half diagonal (a zoom in by 2×); deeper,
 * the tables' radii are needlessly short and a fresh reference at the new center pays for itself.
 */
const REUSE_SPAN_LOG2 = 3;
/** Fractional bits an orbit may lack for the view (of its margin beyond the pixel size, `orbitBits`). */
const BITS_SLACK = 8;

/** What a reference orbit depends on besides its point. */
function referenceKey(plan: DeepPlan): string {
  return JSON.stringify([plan.plane, plan.power, plan.c, plan.maxiter, plan.bailout]);
}

/** The reference of a double-delta frame: the last one where it still serves, else the view center. */
function referenceFor(frame: DeepFrame, geometry: PixelGeometry): Reference {
  const { plan } = frame;
  const key = referenceKey(plan);
  const own = maxOffsetLog2(frame.width, frame.height, geometry);
  const r = reference;
  if (r?.key === key && r.bits >= geometry.bits - BITS_SLACK && own >= r.logMaxDc - REUSE_SPAN_LOG2) {
    const bits = Math.max(r.bits, geometry.bits);
    const apart = (axis: 0 | 1) =>
      fixedToNumber(decimalToFixed(plan.center[axis], bits) - decimalToFixed(r.center[axis], bits), bits);
    const origin = [apart(0), apart(1)] as const;
    if (Math.log2(Math.hypot(origin[0], origin[1]) + 2 ** own) <= r.logMaxDc) return { ...r, origin };
  }
  reference = { key, center: plan.center, bits: geometry.bits, logMaxDc: own + Math.log2(REFERENCE_REACH) };
  return reference;
}

/**
 * `gpu`: the backend's delta passes; a plan with double deltas never calls them. The same frame again (a
 * new coloring) gets the last channels back at once, their times zero: nothing was computed for it. With a
 * raise, the last frame serves when its raise answers the same censuses alike (they are asked again), or
 * when it is this view at this limit (the raise then goes on from it).
 */
export async function deepChannels(
  frame: DeepFrame,
  gpu: DeltaPasses,
  opts: DeepOptions = {},
): Promise<DeepChannels> {
  const key = frameKey(frame, gpu);
  const total = frame.width * frame.height + 1;
  const hit = last;
  const raise = opts.raiseLimit;
  if (hit && !raise && hit.final === key) {
    opts.onProgress?.(total, total);
    return again(hit.channels);
  }
  const steps: RaiseStep[] = [];
  let first: Computed;
  let raising = raise !== undefined;
  if (hit && raise && hit.start === key && hit.raised) {
    // the raise is asked the censuses it was asked before; where it answers otherwise, the frame goes on
    // from its answer (a raise may count its calls, so none is asked twice)
    const diverged = replay(hit.steps, raise, steps);
    if (!diverged) {
      opts.onProgress?.(total, total);
      return again(hit.channels);
    }
    const at = diverged.answer ?? diverged.at;
    first = await computeChannels(at ? { ...frame, plan: at.plan } : frame, at?.gpu ?? gpu, opts, true);
    raising = diverged.answer !== undefined;
  } else if (hit?.final === key && raise) {
    first = {
      channels: unraised(again(hit.channels)),
      ...(hit.resume ? { resume: hit.resume } : {}),
      ...(hit.kept ? { kept: hit.kept } : {}),
      ...(hit.mapKept ? { mapKept: hit.mapKept } : {}),
    };
  } else {
    first = await computeChannels(frame, gpu, opts, raise !== undefined);
  }
  const done = raise && raising ? await raised(frame, first, raise, opts, steps) : withStart(frame, first);
  last = {
    start: key,
    final: frameKey({ ...frame, plan: done.channels.plan }, gpu),
    channels: done.channels,
    steps,
    raised: raise !== undefined,
    ...(done.resume ? { resume: done.resume } : {}),
    ...(done.kept ? { kept: done.kept } : {}),
    ...(done.mapKept ? { mapKept: done.mapKept } : {}),
  };
  return done.channels;
}

/**
 * Asks `raise` the recorded censuses again, recording its answers in `steps`: undefined when it answers
 * each as before, else its differing answer and the raise the frame had reached before it.
 */
function replay(
  recorded: readonly RaiseStep[],
  raise: NonNullable<DeepOptions['raiseLimit']>,
  steps: RaiseStep[],
): { answer: DeepRaised | undefined; at: DeepRaised | undefined } | undefined {
  let at: DeepRaised | undefined;
  for (const record of recorded) {
    const now = step(record.census, raise(record.census));
    steps.push(now);
    if (now.plan !== record.plan) return { answer: now.raised, at };
    at = now.raised;
  }
  return undefined;
}

/** A frame computed at a raise's answer without raising further: its start noted. */
function withStart(frame: DeepFrame, computed: Computed): Computed {
  const limit = frame.plan.maxiter;
  if (computed.channels.plan.maxiter === limit) return computed;
  return { ...computed, channels: { ...computed.channels, raisedFrom: limit } };
}

/** Channels of a raised frame as those of its final limit, before any raise. */
function unraised(channels: DeepChannels): DeepChannels {
  const { pixels, plan, census, orbit, ms, compileMs, draws, stats } = channels;
  const { reiterated, resumed, ...own } = stats;
  const raised = reiterated !== undefined || resumed !== undefined;
  return { pixels, plan, census, orbit, ms, compileMs, draws, stats: raised ? own : stats };
}

/**
 * The census of corrected channels: of the pixels with count −1, `proven` were proven bounded (undefined: the
 * frame checks none) and the rest still running at the limit.
 */
export function pixelCensus(pixels: Float32Array, proven?: number): PixelCensus {
  let bounded = 0;
  for (let k = 0; k < pixels.length; k += 4) if (pixels[k]! < 0) bounded++;
  const points = pixels.length / 4;
  if (proven === undefined) return { points, proven: 0, atLimit: bounded, provesNone: true };
  return { points, proven, atLimit: bounded - proven };
}

/** Two plans of the same view (reference, map, image) that differ at most in their limit. */
function sameViewBut(a: DeepPlan, b: DeepPlan): boolean {
  return JSON.stringify({ ...a, maxiter: 0 }) === JSON.stringify({ ...b, maxiter: 0 });
}

/**
 * Raises the limit of a computed frame while `raise` answers with a higher one, each step continuing the
 * last (double deltas) or computing the view at the new limit; `steps` records what it was asked.
 */
async function raised(
  frame: DeepFrame,
  first: Computed,
  raise: NonNullable<DeepOptions['raiseLimit']>,
  opts: DeepOptions,
  steps: RaiseStep[],
): Promise<Computed> {
  let current = first;
  let reiterated = 0;
  let resumed = 0;
  // the raise's frames are not shown as they fill in: the first one was
  const quiet: DeepOptions = {
    ...(opts.signal ? { signal: opts.signal } : {}),
    ...(opts.onProgress ? { onProgress: opts.onProgress } : {}),
  };
  for (;;) {
    throwIfAborted(opts.signal);
    const census = current.channels.census;
    const next = raise(census);
    steps.push(step(census, next));
    const plan = current.channels.plan;
    if (!next || !(next.plan.maxiter > plan.maxiter)) break;
    const nextFrame = { ...frame, plan: next.plan };
    const same = sameViewBut(plan, next.plan);
    const computed =
      current.resume && same
        ? await continueDoubles(nextFrame, current.resume, quiet)
        : current.kept && same && current.kept.backend === next.gpu.backend
          ? await continueDeltas(nextFrame, next.gpu, current.kept, quiet)
          : current.mapKept && same && next.plan.steps
            ? await mapChannels(nextFrame, next.plan.steps, quiet, { from: current.mapKept })
            : await computeChannels(nextFrame, next.gpu, quiet, true);
    reiterated += computed.channels.stats.reiterated ?? frame.width * frame.height;
    resumed += computed.channels.stats.resumed ?? 0;
    current = { ...computed, channels: summed(current.channels, computed.channels) };
  }
  if (current.channels.plan.maxiter === frame.plan.maxiter) return current;
  const channels = current.channels;
  return {
    ...current,
    channels: {
      ...channels,
      raisedFrom: frame.plan.maxiter,
      stats: { ...channels.stats, reiterated, resumed },
    },
  };
}

/** The channels of `next`, with the times of both frames: a raise's cost is the frame's. */
function summed(before: DeepChannels, next: DeepChannels): DeepChannels {
  const a = before.stats;
  const b = next.stats;
  return {
    ...next,
    ms: before.ms + next.ms,
    compileMs: before.compileMs + next.compileMs,
    draws: before.draws + next.draws,
    stats: {
      ...b,
      blaMs: a.blaMs + b.blaMs,
      referenceMs: a.referenceMs + b.referenceMs,
      iterateMs: a.iterateMs + b.iterateMs,
      correctMs: a.correctMs + b.correctMs,
      readbackMs: a.readbackMs + b.readbackMs,
    },
  };
}

/**
 * A double-delta frame continued at a higher limit of the same view: against the same reference, whose
 * orbit serves any limit once it escaped (a rebase then starts every delta over at its start) and runs on
 * to the new limit otherwise; then only the pixels whose reach that limit attains are iterated again.
 */
async function continueDoubles(frame: DeepFrame, resume: Resume, opts: DeepOptions): Promise<Computed> {
  const { plan } = frame;
  const { ref, state, bits, orbit: before } = resume;
  const start = performance.now();
  const orbit = await longerOrbit(plan, before, state.maxiter, ref.center, bits, opts.signal);
  throwIfAborted(opts.signal);
  const referenceMs = orbit === before ? 0 : performance.now() - start;
  const tablesStart = performance.now();
  const tables = await planTables(plan, orbit, ref.logMaxDc, opts.signal);
  const blaMs = performance.now() - tablesStart;
  // the reference now serves this limit: a frame of it later (a recoloring, a pan) finds it
  if (reference && reference.center === ref.center && 'key' in ref) {
    reference = { ...reference, key: referenceKey(plan), orbit, tables };
  }
  return cpuChannels(frame, orbit, ref, opts, { start, referenceMs, blaMs, tablesReused: false }, bits, {
    from: state,
  });
}

/**
 * The reference orbit of `before` (computed to `limit`) for the plan's higher limit: the same, where it
 * escaped before `limit` (it then serves any limit), else run again to the new limit.
 */
function longerOrbit(
  plan: DeepPlan,
  before: ReferenceOrbit,
  limit: number,
  center: DeepPlan['center'],
  bits: number,
  signal: AbortSignal | undefined,
): Promise<ReferenceOrbit> {
  const escaped = before.main.length - 1 < limit && before.rebase.length - 1 < limit;
  return escaped ? Promise.resolve(before) : planOrbit(plan, center, bits, signal);
}

/**
 * A float32-delta frame continued at a higher limit of the same view by the same backend's passes: against
 * the same reference (the view's center), iterating again only the pixels the kept states continue; the
 * rest keep their channels, and the flagged pixels are corrected at the new limit.
 */
async function continueDeltas(
  frame: DeepFrame,
  gpu: DeltaPasses,
  kept: KeptFrame,
  opts: DeepOptions,
): Promise<Computed> {
  const { plan } = frame;
  const start = performance.now();
  const geometry = pixelGeometry(viewOf(frame));
  const orbit = await longerOrbit(
    plan,
    kept.orbit,
    kept.deltas.limit,
    plan.center,
    geometry.bits,
    opts.signal,
  );
  throwIfAborted(opts.signal);
  const referenceMs = orbit === kept.orbit ? 0 : performance.now() - start;
  const tablesStart = performance.now();
  const logMaxDc = maxOffsetLog2(frame.width, frame.height, geometry);
  const tables = await planTables(plan, orbit, logMaxDc, opts.signal);
  const times = { start, referenceMs, blaMs: performance.now() - tablesStart };
  const computed = await deltaChannels(frame, gpu, orbit, tables, times, opts, { from: kept.deltas });
  const count = kept.deltas.states.length / KEPT_ENTRY;
  const stats = { ...computed.channels.stats, reiterated: count, resumed: count };
  return { ...computed, channels: { ...computed.channels, stats } };
}

/**
 * Starts what any deep frame's first pixels wait for before its scene is known (while the view's limit is
 * probed and the renderer is made): the reference orbit's worker and the CPU's worker pool (its deltas, or
 * its correction), with their scripts. Starting them again is a no-op.
 */
export function prepareDeepFrame(): void {
  startOrbitWorker();
  startPoolSoon();
}

/**
 * Starts the reference orbit of a page's first deep frame while what the frame waits for before it starts
 * (its renderer, whose device decides between GPU and CPU deltas) is made: either way a first frame takes
 * its reference at the view's center and precision, so its own request joins the orbit under way. Past the
 * first frame a reference may be reused off center, and nothing is started; `signal` cancels the orbit
 * unless the frame has joined it.
 */
export function prefetchOrbit(frame: DeepFrame, signal?: AbortSignal): void {
  const { plan } = frame;
  if (reference || plan.steps) return;
  planOrbit(plan, plan.center, pixelGeometry(viewOf(frame)).bits, signal).catch(() => undefined);
}

/** The row pool started, its module loaded first; a failed load fails the step that needs the pool. */
function startPoolSoon(): void {
  void import('./rowPool.ts').then(
    (pool) => pool.startPool(),
    () => undefined,
  );
}

/** The BLA tables of the plan's `orbit` for offsets up to 2^`logMaxDc`, built in slices; aborts as `planOrbit`. */
function planTables(
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  logMaxDc: number,
  signal: AbortSignal | undefined,
): ReturnType<typeof viewBlaSliced> {
  return viewBlaSliced(orbit, plan.plane === 'parameter', plan.power, logMaxDc, signal).catch(
    abortedAs(signal),
  );
}

/** The plan's reference orbit of `center` at `bits`; rejects with an AbortError once `signal` fires. */
function planOrbit(
  plan: DeepPlan,
  center: DeepPlan['center'],
  bits: number,
  signal: AbortSignal | undefined,
): Promise<ReferenceOrbit> {
  return computeReferenceOrbit(
    {
      plane: plan.plane,
      power: plan.power,
      center,
      ...(plan.c ? { c: plan.c } : {}),
      maxiter: plan.maxiter,
      bailout: plan.bailout,
      bits,
    },
    signal,
  ).catch(abortedAs(signal));
}

/** `keep`: the frame keeps what a raise of its limit continues from (double deltas, float32 ones, maps). */
async function computeChannels(
  frame: DeepFrame,
  gpu: DeltaPasses,
  opts: DeepOptions,
  keep: boolean,
): Promise<Computed> {
  const { plan } = frame;
  // a map given as opcodes has its own reference and delta step (`precision/maps`)
  if (plan.steps) return mapChannels(frame, plan.steps, opts, keep ? {} : undefined);
  const view = viewOf(frame);
  const geometry = pixelGeometry(view);
  const start = performance.now();
  // the CPU's worker pool starts while the orbit runs: its deltas (or its correction) come next
  if (plan.deltas === 'double' || plan.correction === 'pool') startPoolSoon();
  // only double deltas take a reference off the view center (the GPU passes map pixels from the center)
  const ref: Reference | DeepReference =
    plan.deltas === 'double'
      ? referenceFor(frame, geometry)
      : { center: plan.center, logMaxDc: maxOffsetLog2(frame.width, frame.height, geometry) };
  const bits = 'bits' in ref ? ref.bits : geometry.bits;
  const orbit = await planOrbit(plan, ref.center, bits, opts.signal);
  throwIfAborted(opts.signal);
  // the same orbit object: nothing was computed for this frame
  const orbitReused = 'key' in ref && ref.orbit === orbit;
  const referenceMs = orbitReused ? 0 : performance.now() - start;
  // The BLA tables in slices, so a long orbit's do not freeze the page; both paths below find them built.
  const tablesStart = performance.now();
  const tables = await planTables(plan, orbit, ref.logMaxDc, opts.signal);
  const tablesReused = 'key' in ref && ref.tables === tables;
  // timed, not `tables.ms`: tables the last frame built are reused at no cost
  const blaMs = tablesReused ? 0 : performance.now() - tablesStart;
  if ('key' in ref && reference?.key === ref.key && reference.center === ref.center) {
    reference.orbit = orbit;
    reference.tables = tables;
  }
  if (plan.deltas === 'double') {
    const times = { start, referenceMs, blaMs, tablesReused };
    return cpuChannels(frame, orbit, ref, opts, times, bits, { keep });
  }

  const times = { start, referenceMs, blaMs };
  return deltaChannels(frame, gpu, orbit, tables, times, opts, keep ? {} : undefined);
}

/**
 * The channels of a float32-delta frame: the backend's passes (shown first as a coarse image where asked),
 * then the CPU's correction of the pixels they flag. `keep`: as `DeltaPasses.iterate`'s.
 */
async function deltaChannels(
  frame: DeepFrame,
  gpu: DeltaPasses,
  orbit: ReferenceOrbit,
  tables: ViewBla,
  times: { readonly start: number; readonly referenceMs: number; readonly blaMs: number },
  opts: DeepOptions,
  keep: DeltaKeep | undefined,
): Promise<Computed> {
  const { plan } = frame;
  const { start, referenceMs, blaMs } = times;
  const total = frame.width * frame.height;
  const iterateStart = performance.now();
  if (opts.onCoarse && !keep?.from) await gpuFirstLook(frame, gpu, orbit, tables, opts);
  const passes = await gpu.iterate(frame, orbit, tables, opts, keep);
  const correctStart = performance.now();
  const correction =
    passes.flagged > 0
      ? await correct(passes.pixels, frame, orbit, tables.tables, opts.signal)
      : { corrected: 0, backwardMax: 0 };
  const correctMs = performance.now() - correctStart;
  opts.onProgress?.(total + 1, total + 1);
  const channels: DeepChannels = {
    pixels: passes.pixels,
    plan,
    census: pixelCensus(passes.pixels),
    orbit,
    ms: performance.now() - start,
    compileMs: passes.compileMs,
    draws: passes.draws,
    stats: {
      precision: 'perturbation',
      corrected: correction.corrected,
      correctedRate: correction.corrected / total,
      backwardMax: Math.max(passes.backwardMax, correction.backwardMax),
      blaLevels: tables.tables.main.levels,
      blaMs,
      referenceMs,
      referenceLength: orbit.main.length,
      iterateMs: correctStart - iterateStart - passes.readbackMs,
      correctMs,
      colorMs: 0,
      readbackMs: passes.readbackMs,
    },
  };
  const kept = passes.kept && { orbit, deltas: passes.kept, backend: gpu.backend };
  return { channels, ...(kept ? { kept } : {}) };
}

/**
 * A GPU-delta frame shown as it fills in: first the same view at one pixel per block of the coarsest pass's
 * step (a 1/256 of the frame's work), by the same passes with the same orbit and tables, shown uncorrected;
 * then the frame itself, whose channels are the one-pass ones. The coarse pixels sit at their blocks'
 * centers, not on the frame's grid, so the frame computes every pixel again rather than reusing them.
 */
async function gpuFirstLook(
  frame: DeepFrame,
  gpu: DeltaPasses,
  orbit: ReferenceOrbit,
  tables: ViewBla,
  opts: DeepOptions,
): Promise<void> {
  const step = COARSE_STEPS[0];
  const width = Math.ceil(frame.width / step);
  const height = Math.ceil(frame.height / step);
  opts.onPass?.(1, 2);
  const coarse = await gpu.iterate({ ...frame, width, height }, orbit, tables, {
    ...(opts.signal ? { signal: opts.signal } : {}),
  });
  throwIfAborted(opts.signal);
  const grid = coarse.pixels;
  // a preview is not corrected: its flagged pixels show their float32 counts, unmarked
  for (let k = 1; k < grid.length; k += 4) grid[k] = grid[k]! % 2;
  let filled: Float32Array | undefined;
  opts.onCoarse?.({
    get pixels() {
      filled ??= gridFill(grid, frame.width, frame.height, step);
      return filled;
    },
    grid,
    step,
    pass: 1,
    passes: 2,
  });
  opts.onPass?.(2, 2);
}

/**
 * Recomputes the pixels the GPU flagged (class + 2): in the worker pool with double deltas where the pixels
 * are inside the double range, else on the main thread with the extended-exponent mirror.
 */
async function correct(
  raw: Float32Array,
  frame: DeepFrame,
  orbit: ReferenceOrbit,
  tables: BlaPair,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number }> {
  const view = viewOf(frame);
  if (frame.plan.correction === 'pool') {
    const { correctWithDoubles } = await import('./doubleDeltas.ts');
    return correctWithDoubles(raw, view, frame.plan, orbit, frame.keepTrap, tables, signal).catch(
      abortedAs(signal),
    );
  }
  return correctUnreliable(raw, view, frame.plan, orbit, frame.keepTrap, tables, () =>
    throwIfAborted(signal),
  );
}

/**
 * The channels of a map plan, iterated by the CPU's map workers (`maps/mapFrame.ts`). `keep`: keep what a
 * raise of the limit continues (`MapKept`), and with `from` continue a lower limit's frame of the view.
 */
async function mapChannels(
  frame: DeepFrame,
  steps: NonNullable<DeepPlan['steps']>,
  opts: DeepOptions,
  keep?: { readonly from?: MapKept },
): Promise<Computed> {
  const start = performance.now();
  const { mapPixels } = await import('../maps/mapFrame.ts');
  const total = frame.width * frame.height;
  const result = await mapPixels(frame, steps, opts, keep).catch(abortedAs(opts.signal));
  opts.onProgress?.(total + 1, total + 1);
  const continued =
    result.resumed !== undefined ? { reiterated: result.resumed, resumed: result.resumed } : {};
  const channels: DeepChannels = {
    pixels: result.pixels,
    plan: frame.plan,
    census: pixelCensus(result.pixels),
    orbit: result.orbit,
    ms: performance.now() - start,
    compileMs: 0,
    draws: 1,
    stats: {
      precision: 'perturbation-f64',
      corrected: 0,
      correctedRate: 0,
      // a map frame carries no backward-error estimate: 0 stands for none measured
      backwardMax: 0,
      blaLevels: 0,
      blaMs: 0,
      referenceMs: result.referenceMs,
      referenceLength: result.orbit.main.length,
      iterateMs: performance.now() - start - result.referenceMs,
      correctMs: 0,
      colorMs: 0,
      readbackMs: 0,
      ...continued,
    },
  };
  return { channels, ...(result.kept ? { mapKept: result.kept } : {}) };
}

/**
 * `times.tablesReused`: the last frame's tables, whose double-delta forms are built already. `bits`: the
 * orbit's precision; `raise`: keep the state a raise continues from, or continue one.
 */
async function cpuChannels(
  frame: DeepFrame,
  orbit: ReferenceOrbit,
  ref: DeepReference,
  opts: DeepOptions,
  times: {
    readonly start: number;
    readonly referenceMs: number;
    readonly blaMs: number;
    readonly tablesReused: boolean;
  },
  bits: number,
  raise: RaiseState,
): Promise<Computed> {
  const { doubleDeltaChannels } = await import('./doubleDeltas.ts');
  const total = frame.width * frame.height;
  const result = await doubleDeltaChannels(
    viewOf(frame),
    frame.plan,
    orbit,
    frame.keepTrap,
    {
      ...(opts.signal ? { signal: opts.signal } : {}),
      ...(opts.onPass ? { onPass: opts.onPass } : {}),
      ...(opts.onCoarse ? { onCoarse: opts.onCoarse } : {}),
      // the last step (correction, coloring) shows as the final sliver of progress
      onProgress: (done) => opts.onProgress?.(done, total + 1),
    },
    ref,
    raise,
  ).catch(abortedAs(opts.signal));
  opts.onProgress?.(total + 1, total + 1);
  const channels: DeepChannels = {
    pixels: result.pixels,
    plan: frame.plan,
    census: pixelCensus(result.pixels, result.proven),
    orbit,
    ms: performance.now() - times.start,
    compileMs: 0,
    draws: 1,
    stats: {
      precision: 'perturbation-f64',
      corrected: result.corrected,
      correctedRate: result.corrected / total,
      backwardMax: result.backwardMax,
      blaLevels: result.blaLevels,
      blaMs: times.tablesReused ? 0 : times.blaMs + result.blaMs,
      referenceMs: times.referenceMs,
      referenceLength: orbit.main.length,
      iterateMs: result.iterateMs,
      correctMs: result.correctMs,
      colorMs: 0,
      readbackMs: 0,
      ...(result.reiterated !== undefined ? { reiterated: result.reiterated } : {}),
      ...(result.resumed !== undefined ? { resumed: result.resumed } : {}),
    },
  };
  return { channels, ...(result.state ? { resume: { ref, bits, orbit, state: result.state } } : {}) };
}
