import type { IterationLimit } from '../schema/fields.ts';
import type { z } from '../schema/zod.ts';
import type { LineSink, LineView } from './lineSink.ts';

/**
 * The plugin API. Every fractal, render method and coloring is one object of these shapes, registered in
 * `registry/registry.ts`. A plugin owns its parameter schema (zod, with defaults), how each parameter
 * interpolates between keyframes, the shader chunks it contributes and a CPU reference the tests compare with.
 */

/** How one parameter moves between keyframes (see `document/animation/keyframes.ts`). */
export type InterpolationKind = 'linear' | 'log' | 'angle' | 'color' | 'step' | 'decimal' | 'logDecimal';

export type Interpolation<P> = { readonly [K in keyof P]?: InterpolationKind };

export type UniformValue = number | boolean | readonly number[] | readonly (readonly number[])[];
export type Uniforms = Readonly<Record<string, UniformValue>>;

/**
 * A plugin's share of a GPU program. Chunks are paths under `src/shaders/` without extension; the assembler
 * includes each once, in order. Slots let a chunk contribute lines inside another chunk's function body (an
 * orbit trap's per-iteration update, say) so a scene that does not need it carries none of its code.
 */
export interface ShaderPart {
  readonly chunks: readonly string[];
  readonly defines?: Readonly<Record<string, string | number | boolean>>;
  readonly slots?: Readonly<Record<string, readonly string[]>>;
  readonly uniforms: Uniforms;
  /**
   * Chunk texts made at run time (from a formula's tree, say), by name and language: the assembler finds a
   * chunk here before the library, in the language it assembles. The source they give is the program's
   * cache key, as for library chunks.
   */
  readonly generatedChunks?: Readonly<Record<string, GeneratedText>>;
}

/**
 * One generated chunk in each shading language: a GPU program is GLSL or WGSL, and either may be asked, so a
 * generator writes both (what WebGL2 draws, WebGPU draws too).
 */
export interface GeneratedText {
  readonly glsl: string;
  readonly wgsl: string;
}

export type RenderMethodId = 'complexPlot' | 'rayMarch' | 'draw';
export type RendererId = 'webgl2' | 'canvas2d';
export type FractalKind = 'escape' | 'distance' | 'line';

/** Channels a complex-plot fractal writes per pixel; colorings read only these (the paper's section 7.4). */
export interface EscapeChannels {
  /** iterations to escape (or to converge, for Newton); -1 when it did not */
  count: number;
  /** 0 escaped, 1 bounded; for root finders the index of the root, -1 none */
  cls: number;
  /** continuous (normalized) iteration count, for smooth coloring */
  nu: number;
  /** minimum distance of the orbit to the trap (only computed when a coloring needs it) */
  trap: number;
  /**
   * CPU references only: the point's end is final, so no higher limit changes its count: proven bounded (an
   * interior test, an orbit that repeats), or for a root finder proven never to converge (a vanishing
   * derivative, divergence, a stall away from every root); absent where the count merely ran out of iterations.
   */
  proven?: true;
}

/** Optional channels a coloring can ask the fractal to compute. */
export type ChannelNeed = 'trap';

export interface PluginBase<S extends z.ZodType = z.ZodType> {
  readonly id: string;
  readonly label: string;
  readonly description: string;
  /** Strict object schema of the parameters, discriminator included, every field defaulted. */
  readonly schema: S;
  readonly interpolation: Interpolation<z.output<S>>;
}

export interface FractalContext {
  /** Optional per-iteration work requested by the coloring. */
  readonly needs: readonly ChannelNeed[];
}

/** The plane a deep view's map iterates on (see `DeepMap`). */
export type DeepPlane = 'parameter' | 'dynamical';

/**
 * An escape-time fractal's map as the deep-zoom pipeline iterates it. Plain data, because the workers that
 * compute reference orbits and delta rows receive it in messages: z ← z^power + c on the parameter plane
 * (z₀ = 0 and c the pixel's point, so a delta step adds δc) or on the dynamical plane (z₀ the point, c fixed).
 * The pipeline derives the reference-orbit step, the delta step and the BLA coefficients from it.
 */
export interface DeepMap {
  readonly plane: DeepPlane;
  /** integer ≥ 2 */
  readonly power: number;
  /** the fixed c of the dynamical plane */
  readonly c?: readonly [number, number];
  readonly iterations: number;
  readonly bailout: number;
  /**
   * The map as steps of opcodes applied in turn, in place of z^power + c (parameter plane only; `power` is
   * then the growth exponent for smooth counts). Such a map is perturbed with double deltas on the CPU.
   */
  readonly steps?: readonly MapExpr[];
}

/**
 * A map as opcodes (plain data): an expression in z (the orbit) and c (the parameter); `abs` takes a real
 * operand. The deep pipeline iterates such steps, applied in turn, where the map is not a power map.
 */
export type MapExpr =
  | { readonly op: 'z' }
  | { readonly op: 'c' }
  | { readonly op: 'const'; readonly re: number; readonly im: number }
  | { readonly op: 'add' | 'sub' | 'mul' | 'div'; readonly a: MapExpr; readonly b: MapExpr }
  | { readonly op: 'neg' | 're' | 'im' | 'abs' | 'conj'; readonly a: MapExpr }
  | { readonly op: 'pow'; readonly a: MapExpr; readonly n: number };

/** What an escape-time fractal offers past float32. */
export interface DeepSupport {
  /** The map the deep pipeline perturbs, or why it cannot perturb it (the df64 part may still draw it). */
  readonly map: DeepMap | string;
  /**
   * The fractal's df64 (float-float) program part for the coloring's needs, interior tests included; the
   * pixel mapping is the pipeline's. Absent: no df64, so `auto` goes from float32 to perturbation.
   */
  df64?(ctx: FractalContext): ShaderPart;
}

export interface EscapeFractalPlugin<S extends z.ZodType = z.ZodType> extends PluginBase<S> {
  readonly kind: 'escape';
  readonly methods: readonly RenderMethodId[];
  readonly defaultColoring: string;
  /** The iteration cap of the given parameters, or `"auto"` (the scene chooses one per frame). */
  iterations(params: z.output<S>): IterationLimit;
  /**
   * Where `iterations` defaults to `"auto"`: the document version that made it the default and the fixed
   * limit a keyframe that left the field out meant before it, which older documents keep
   * (`document/migrations.ts`). Absent: the default is a fixed limit.
   */
  readonly autoDefault?: { readonly since: number; readonly formerly: number };
  /** The same parameters at a fixed limit: what the scene passes on once it has resolved `"auto"`. */
  withLimit(params: z.output<S>, iterations: number): z.output<S>;
  shader(params: z.output<S>, ctx: FractalContext): ShaderPart;
  /** CPU reference in double precision, following the same conventions as the GPU chunk. */
  reference(params: z.output<S>, ctx: FractalContext): (x: number, y: number) => EscapeChannels;
  /** Deep-zoom support at these parameters, or why there is none (shown as a notice). Absent: none. */
  deep?(params: z.output<S>): DeepSupport | string;
  /** Named parameter sets worth a menu entry (the Burning Ship formula, say). */
  readonly presets?: Readonly<Record<string, Readonly<Partial<z.output<S>>>>>;
}

export interface DistanceFractalPlugin<S extends z.ZodType = z.ZodType> extends PluginBase<S> {
  readonly kind: 'distance';
  readonly methods: readonly RenderMethodId[];
  readonly defaultColoring: string;
  iterations(params: z.output<S>): number;
  shader(params: z.output<S>, ctx: FractalContext): ShaderPart;
  /** CPU distance estimate at a point (the tests march rays with it). */
  distance(params: z.output<S>): (x: number, y: number, z: number) => number;
  /** Radius of a sphere about the origin holding the whole surface: rays start where they enter it. */
  bound(params: z.output<S>): number;
  /** Render parameters a new keyframe of this fractal starts with (a camera that frames it). */
  readonly defaultRender?: Readonly<Record<string, unknown>>;
}

export interface LineFractalPlugin<S extends z.ZodType = z.ZodType> extends PluginBase<S> {
  readonly kind: 'line';
  readonly methods: readonly RenderMethodId[];
  readonly defaultColoring: string;
  /** Emits the primitives a view shows: culled to the view, recursing until pieces are about half a pixel. */
  draw(params: z.output<S>, view: LineView, sink: LineSink): void;
  /** Named parameter sets worth a menu entry (the tree that forms a Sierpiński triangle). */
  readonly presets?: Readonly<Record<string, Readonly<Partial<z.output<S>>>>>;
  /** Plain-language warnings about the parameters (a curve that is no longer nowhere differentiable, say). */
  notices?(params: z.output<S>): readonly string[];
}

export type FractalPlugin = EscapeFractalPlugin | DistanceFractalPlugin | LineFractalPlugin;

export interface ColoringContext {
  /** iteration cap of the fractal, to normalize counts */
  readonly iterations: number;
  /**
   * For a coloring that fits its palette to the view (`fitsView`): quantiles of `fitLevel` over the view's
   * escaped pixels, lowest first (`colorings/fit.ts`, sampled by `scene/viewLevels.ts`); undefined when
   * nothing in the view escapes or the sampling does not resolve the view.
   */
  readonly viewLevels?: readonly number[];
}

export interface ColoringPlugin<S extends z.ZodType = z.ZodType> extends PluginBase<S> {
  readonly appliesTo: readonly FractalKind[];
  readonly needs: readonly ChannelNeed[];
  /** Whether these parameters map counts by the view's own range, so the scene samples it first. */
  fitsView?(params: z.output<S>): boolean;
  /** Defines `vec3 coloring(Channels ch, vec2 pixel)` for GPU render methods. */
  shader?(params: z.output<S>, ctx: ColoringContext): ShaderPart;
  /** CPU reference of the same mapping: channels and pixel (i, j) to linear RGB in [0, 1]. */
  reference?(
    params: z.output<S>,
    ctx: ColoringContext,
  ): (ch: EscapeChannels, i: number, j: number) => [number, number, number];
  /** For line fractals: the background and a color (0xRRGGBB) per primitive from its depth, branch and t. */
  lineStyle?(params: z.output<S>): LineStyle;
}

export interface LineStyle {
  readonly background: number;
  color(depth: number, branch: number, t: number): number;
}

export interface ViewSize {
  readonly width: number;
  readonly height: number;
}

export interface RenderMethodPlugin<S extends z.ZodType = z.ZodType> extends PluginBase<S> {
  readonly renderer: RendererId;
  readonly fractalKinds: readonly FractalKind[];
  /** The program's `main()` and whatever it needs, for GPU methods. */
  shader?(params: z.output<S>, size: ViewSize): ShaderPart;
  /** Chunks for `main()`'s output slot per output mode, when not `output/color` and `output/raw`. */
  readonly outputChunks?: { readonly color: string; readonly raw: string };
  /**
   * Worst-case work per pixel in plain float32 iterations, for sizing watchdog-safe tiles, when a pixel
   * costs more than the fractal's iteration cap (a ray runs many estimates).
   */
  pixelCost?(params: z.output<S>, iterations: number): number;
}
