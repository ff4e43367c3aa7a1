import { MAP_STATE } from './mapPerturbation.ts';

/**
 * What a map frame keeps for a raise of its limit: per pixel a raise continues, its state (`MAP_STATE`); the
 * rest end alike at every higher limit and keep their channels. Kept sparse: at a raise most pixels have
 * escaped for good.
 */
export interface MapKept {
  /** the limit the frame ran to */
  readonly limit: number;
  /** the references it ran against (`referencesKey`): a raise continues against the same only */
  readonly references: string;
  /** [count, class, nu, trap] rows from the top */
  readonly pixels: Float32Array;
  /** per pixel its entry in `states`, or −1 */
  readonly entry: Int32Array;
  /** `MAP_STATE` numbers an entry */
  readonly states: Float64Array;
}

/** Gathers a frame's kept states band by band (`MapBand.kept`, dense), keeping the pixels a raise continues. */
export class MapKeptBuilder {
  readonly #width: number;
  readonly #entry: Int32Array;
  readonly #chunks: Float64Array[] = [];
  #count = 0;

  constructor(
    width: number,
    height: number,
    readonly limit: number,
    readonly references: string,
  ) {
    this.#width = width;
    this.#entry = new Int32Array(width * height).fill(-1);
  }

  /** Rows j0 ≤ j < j1's states, `MAP_STATE` numbers a pixel (n = 0: none). */
  add(j0: number, j1: number, kept: Float64Array): void {
    const n = (j1 - j0) * this.#width;
    let used = 0;
    for (let q = 0; q < n; q++) if (kept[MAP_STATE * q] !== 0) used++;
    const chunk = new Float64Array(used * MAP_STATE);
    let at = 0;
    for (let q = 0; q < n; q++) {
      const s = MAP_STATE * q;
      if (kept[s] === 0) continue;
      chunk.set(kept.subarray(s, s + MAP_STATE), at * MAP_STATE);
      this.#entry[j0 * this.#width + q] = this.#count + at;
      at++;
    }
    this.#chunks.push(chunk);
    this.#count += used;
  }

  finish(pixels: Float32Array): MapKept {
    const states = new Float64Array(this.#count * MAP_STATE);
    let at = 0;
    for (const chunk of this.#chunks) {
      states.set(chunk, at);
      at += chunk.length;
    }
    const { limit, references } = this;
    return { limit, references, pixels, entry: this.#entry, states };
  }
}

/** Rows j0 ≤ j < j1 of a raise of `kept`: the state each pixel continues from (n = 0: none) and its channels. */
export function bandFrom(
  kept: MapKept,
  j0: number,
  j1: number,
  width: number,
): { states: Float64Array; before: Float32Array } {
  const n = (j1 - j0) * width;
  const states = new Float64Array(n * MAP_STATE);
  for (let q = 0; q < n; q++) {
    const e = kept.entry[j0 * width + q]!;
    if (e >= 0) states.set(kept.states.subarray(e * MAP_STATE, (e + 1) * MAP_STATE), q * MAP_STATE);
  }
  return { states, before: kept.pixels.slice(4 * j0 * width, 4 * j1 * width) };
}
