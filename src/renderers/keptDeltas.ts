import { KEPT_ENTRY as ENTRY, type KeptDeltas } from '../precision/pipeline/deepFrame.ts';

/**
 * The float32 delta passes' kept states (`KeptDeltas`), shared by both backends: gathered tile by tile from
 * the passes' read-backs, and handed back tile by tile as the states a raise's first pass starts from. A tile's
 * arrays are one vec4 a pixel, its rows from the top, or from the bottom where `bottomUp` (WebGL2's).
 */

/** A tile of the frame: its left column, top row (from the top) and size. */
export interface KeptTile {
  readonly x: number;
  readonly top: number;
  readonly width: number;
  readonly height: number;
  readonly bottomUp: boolean;
}

/** The passes' states of one tile: 0–2 the pixel's own, 3–5 its checkpoint (count 1: none). */
export type TileStates = readonly [
  Float32Array,
  Float32Array,
  Float32Array,
  Float32Array,
  Float32Array,
  Float32Array,
];

/** Class mark of a state at the limit that continues: its rebase test comes first (`deep/perturbation`). */
const TEST_FIRST = 4;

/** Frame index of the tile's pixel k (its arrays' order). */
function frameIndex(tile: KeptTile, k: number, width: number): number {
  const row = Math.floor(k / tile.width);
  const col = k - row * tile.width;
  const top = tile.bottomUp ? tile.top + tile.height - 1 - row : tile.top + row;
  return top * width + tile.x + col;
}

export class KeptDeltasBuilder {
  readonly #width: number;
  readonly #limit: number;
  readonly #channels: Float32Array;
  readonly #entry: Int32Array;
  readonly #chunks: Float32Array[] = [];
  #count = 0;

  constructor(width: number, height: number, limit: number) {
    this.#width = width;
    this.#limit = limit;
    this.#channels = new Float32Array(width * height * 4);
    this.#entry = new Int32Array(width * height).fill(-1);
  }

  /** Takes a finished tile's states: its channels, and an entry per pixel a raise continues. */
  add(tile: KeptTile, states: TileStates): void {
    const [s0, s1, s2, c0, c1, c2] = states;
    const n = tile.width * tile.height;
    const chunk = new Float32Array(n * ENTRY);
    let used = 0;
    for (let k = 0; k < n; k++) {
      const p = frameIndex(tile, k, this.#width);
      const o = 4 * k;
      this.#channels.set(s1.subarray(o, o + 4), 4 * p);
      const at = used * ENTRY;
      if (c1[o]! < -1.5) {
        chunk.set(c0.subarray(o, o + 4), at);
        chunk.set(c1.subarray(o, o + 4), at + 4);
        chunk.set(c2.subarray(o, o + 4), at + 8);
      } else if (s1[o] === -1) {
        // at the limit with no skip refused: its own state, running at the limit
        chunk.set(s0.subarray(o, o + 4), at);
        chunk.set([-this.#limit - 2, TEST_FIRST, s1[o + 2]!, s1[o + 3]!], at + 4);
        chunk.set(s2.subarray(o, o + 4), at + 8);
      } else continue;
      this.#entry[p] = this.#count + used;
      used++;
    }
    this.#chunks.push(chunk.subarray(0, used * ENTRY));
    this.#count += used;
  }

  finish(): KeptDeltas {
    const states = new Float32Array(this.#count * ENTRY);
    let at = 0;
    for (const chunk of this.#chunks) {
      states.set(chunk, at);
      at += chunk.length;
    }
    return {
      limit: this.#limit,
      channels: this.#channels,
      entry: this.#entry,
      states,
    };
  }
}

/**
 * The states a raise's first pass over `tile` starts from: each pixel's kept channels (finished at every
 * higher limit), and for the pixels it continues their entry's states.
 */
export function resumedTile(
  kept: KeptDeltas,
  tile: KeptTile,
  width: number,
): [Float32Array, Float32Array, Float32Array] {
  const n = tile.width * tile.height;
  const s0 = new Float32Array(n * 4);
  const s1 = new Float32Array(n * 4);
  const s2 = new Float32Array(n * 4);
  for (let k = 0; k < n; k++) {
    const p = frameIndex(tile, k, width);
    const o = 4 * k;
    const e = kept.entry[p]!;
    if (e < 0) {
      s1.set(kept.channels.subarray(4 * p, 4 * p + 4), o);
      continue;
    }
    const at = e * ENTRY;
    s0.set(kept.states.subarray(at, at + 4), o);
    s1.set(kept.states.subarray(at + 4, at + 8), o);
    s2.set(kept.states.subarray(at + 8, at + 12), o);
  }
  return [s0, s1, s2];
}

/** A tile's checkpoints before its first pass: none (count 1). */
export function noCheckpoints(pixels: number): Float32Array {
  const c = new Float32Array(pixels * 4);
  for (let k = 0; k < c.length; k += 4) c[k] = 1;
  return c;
}
