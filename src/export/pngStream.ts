import { Zlib } from 'fflate';
import { SLICE_MS } from '../core/work.ts';

/**
 * A PNG written as its rows arrive: 8-bit RGB (the renders are opaque), each row filtered with Sub and fed
 * to one streaming zlib stream, whose output leaves as IDAT chunks of about `chunkBytes`. Nothing holds the
 * whole image, so memory is bounded by what one call passes in, whatever the image's size (a browser canvas
 * stops at a quarter of a gigapixel). The zlib stream is the platform's `CompressionStream` (native code,
 * several times faster than JavaScript deflate on gigapixel images), else fflate's streaming `Zlib`.
 */

export type Deflater = 'native' | 'fflate';

export interface PngStreamOptions {
  /** fflate's zlib level, 0 (store) to 9 (the native stream has one fixed level) */
  readonly level?: 0 | 1 | 2 | 3 | 4 | 5 | 6 | 7 | 8 | 9;
  /** default: native where the platform has `CompressionStream` */
  readonly deflater?: Deflater;
  /** compressed bytes per IDAT chunk (the last one may be shorter) */
  readonly chunkBytes?: number;
  /**
   * Slices of this many filtered bytes, `pause` awaited between them. Default: sized as it goes so that a
   * slice's filtering and deflating take about `SLICE_MS` (the native stream deflates on the calling thread,
   * at a speed that differs by machine and by load, so no fixed size keeps the page answering).
   */
  readonly sliceBytes?: number;
  readonly pause?: () => Promise<void>;
  /** the clock slices are timed by (tests drive it) */
  readonly now?: () => number;
}

/** The first slice, before any is timed, and the bounds of a timed one. */
const FIRST_SLICE_BYTES = 64 << 10;
const MIN_SLICE_BYTES = 16 << 10;
const MAX_SLICE_BYTES = 4 << 20;

/** Receives the file's bytes in order; awaited, so a slow consumer holds the encoder back. */
export type PngSink = (bytes: Uint8Array) => void | Promise<void>;

const SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
/** PNG's limit on width and height (2³¹ − 1). */
const PNG_MAX_SIDE = 0x7fffffff;
const FILTER_SUB = 1;

const CRC_TABLE = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();

/** CRC-32 (ISO 3309, as PNG uses it) of `parts` taken as one byte string. */
export function crc32(...parts: readonly Uint8Array[]): number {
  let c = 0xffffffff;
  for (const bytes of parts)
    for (let k = 0; k < bytes.length; k++) c = CRC_TABLE[(c ^ bytes[k]!) & 0xff]! ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/** One PNG chunk: length, type, data, CRC of type and data. */
export function pngChunk(type: string, data: Uint8Array): Uint8Array {
  const out = new Uint8Array(12 + data.length);
  const view = new DataView(out.buffer);
  view.setUint32(0, data.length);
  const typeBytes = out.subarray(4, 8);
  for (let k = 0; k < 4; k++) typeBytes[k] = type.charCodeAt(k);
  out.set(data, 8);
  view.setUint32(8 + data.length, crc32(typeBytes, data));
  return out;
}

/** A zlib stream fed and drained with back-pressure: `write` resolves once the data is taken. */
interface ZlibStream {
  write(data: Uint8Array, final: boolean): Promise<void>;
}

/** fflate's Zlib: synchronous, its output goes straight to `onData`. */
function fflateStream(
  level: PngStreamOptions['level'],
  onData: (data: Uint8Array) => Promise<void>,
): ZlibStream {
  const zlib = new Zlib({ level: level ?? 6 });
  let out: Uint8Array[] = [];
  zlib.ondata = (data) => void (data.length && out.push(data));
  return {
    async write(data, final) {
      zlib.push(data, final);
      const taken = out;
      out = [];
      for (const piece of taken) await onData(piece);
    },
  };
}

/** CompressionStream('deflate') (zlib format), its output read as it comes and passed to `onData`. */
function nativeStream(onData: (data: Uint8Array) => Promise<void>): ZlibStream {
  const stream = new CompressionStream('deflate');
  const writer = stream.writable.getWriter();
  const reader = stream.readable.getReader();
  const drained = (async () => {
    try {
      for (;;) {
        const { done, value } = await reader.read();
        if (done) return;
        await onData(value);
      }
    } catch (error) {
      // a consumer that failed stops the writer too, so no write waits on a reader that is gone
      void writer.abort(error).catch(() => undefined);
      void reader.cancel(error).catch(() => undefined);
      throw error;
    }
  })();
  // a failure is reported by the write that meets it
  drained.catch(() => undefined);
  return {
    async write(data, final) {
      await Promise.race([writer.write(data as Uint8Array<ArrayBuffer>), drained]);
      if (final) {
        await Promise.race([writer.close(), drained]);
        await drained;
      }
    },
  };
}

export class PngStream {
  readonly width: number;
  readonly height: number;
  readonly #sink: PngSink;
  readonly #zlib: ZlibStream;
  readonly #chunkBytes: number;
  /** rows per slice; undefined: timed */
  readonly #fixedSliceRows: number | undefined;
  #sliceBytes = FIRST_SLICE_BYTES;
  readonly #pause: (() => Promise<void>) | undefined;
  readonly #now: () => number;
  /** time spent waiting for the sink, which is not the page's work and so not a slice's cost */
  #sinkMs = 0;
  /** compressed output not yet sent as an IDAT chunk */
  #pending: Uint8Array[] = [];
  #pendingBytes = 0;
  #rowsWritten = 0;
  #started = false;
  #ended = false;

  constructor(width: number, height: number, sink: PngSink, opts: PngStreamOptions = {}) {
    for (const [name, side] of [
      ['width', width],
      ['height', height],
    ] as const) {
      if (!Number.isInteger(side) || side < 1 || side > PNG_MAX_SIDE)
        throw new RangeError(`PNG ${name}: expected an integer from 1 to ${PNG_MAX_SIDE}, got ${side}`);
    }
    this.width = width;
    this.height = height;
    this.#sink = sink;
    this.#chunkBytes = Math.max(1024, opts.chunkBytes ?? 1 << 20);
    this.#fixedSliceRows =
      opts.sliceBytes === undefined ? undefined : Math.max(1, Math.floor(opts.sliceBytes / (1 + 3 * width)));
    this.#pause = opts.pause;
    this.#now = opts.now ?? (() => performance.now());
    const onData = async (data: Uint8Array) => {
      if (data.length === 0) return;
      this.#pending.push(data);
      this.#pendingBytes += data.length;
      await this.#flush(false);
    };
    const native = (opts.deflater ?? 'native') === 'native' && typeof CompressionStream === 'function';
    this.#zlib = native ? nativeStream(onData) : fflateStream(opts.level, onData);
  }

  /** Rows written so far. */
  get rows(): number {
    return this.#rowsWritten;
  }

  /**
   * Appends the next `rgba.length / (4·width)` rows, RGBA8 from the top; alpha is dropped (opaque renders).
   * Rows must come in order and no more than `height` of them.
   */
  async writeRows(rgba: Uint8Array): Promise<void> {
    if (this.#ended) throw new Error('PNG stream: rows written after the end');
    const rowIn = 4 * this.width;
    if (rgba.length % rowIn !== 0)
      throw new RangeError(
        `PNG stream: ${rgba.length} bytes is not a whole number of ${this.width}-pixel rows`,
      );
    const rows = rgba.length / rowIn;
    if (this.#rowsWritten + rows > this.height)
      throw new RangeError(
        `PNG stream: ${this.#rowsWritten + rows} rows written, the image has ${this.height}`,
      );
    if (!this.#started) await this.#header();
    const rowOut = 1 + 3 * this.width;
    for (let first = 0; first < rows;) {
      const sliceRows = this.#fixedSliceRows ?? Math.max(1, Math.floor(this.#sliceBytes / rowOut));
      const count = Math.min(sliceRows, rows - first);
      const start = this.#now();
      const sinkBefore = this.#sinkMs;
      const filtered = new Uint8Array(count * rowOut);
      for (let r = 0; r < count; r++) {
        const src = (first + r) * rowIn;
        const dst = r * rowOut;
        filtered[dst] = FILTER_SUB;
        // Sub: each byte minus the same channel of the pixel to its left (0 left of the first pixel)
        filtered[dst + 1] = rgba[src]!;
        filtered[dst + 2] = rgba[src + 1]!;
        filtered[dst + 3] = rgba[src + 2]!;
        for (let i = 1; i < this.width; i++) {
          const s = src + 4 * i;
          const d = dst + 1 + 3 * i;
          filtered[d] = rgba[s]! - rgba[s - 4]!;
          filtered[d + 1] = rgba[s + 1]! - rgba[s - 3]!;
          filtered[d + 2] = rgba[s + 2]! - rgba[s - 2]!;
        }
      }
      first += count;
      this.#rowsWritten += count;
      const final = this.#rowsWritten === this.height;
      await this.#zlib.write(filtered, final);
      if (final) await this.#flush(true);
      this.#resize(filtered.length, this.#now() - start - (this.#sinkMs - sinkBefore));
      if (this.#pause && this.#rowsWritten < this.height) await this.#pause();
    }
  }

  /** The next timed slice: the bytes this one's speed gets through in `SLICE_MS`, at most doubling. */
  #resize(bytes: number, ms: number): void {
    const next = ms > 0 ? (bytes * SLICE_MS) / ms : 2 * this.#sliceBytes;
    this.#sliceBytes = Math.min(MAX_SLICE_BYTES, 2 * this.#sliceBytes, Math.max(MIN_SLICE_BYTES, next));
  }

  /** Writes the end of the file; every row must have been written. */
  async end(): Promise<void> {
    if (this.#ended) return;
    if (this.#rowsWritten !== this.height)
      throw new Error(`PNG stream: ended after ${this.#rowsWritten} of ${this.height} rows`);
    this.#ended = true;
    await this.#sink(pngChunk('IEND', new Uint8Array(0)));
  }

  async #header(): Promise<void> {
    this.#started = true;
    const ihdr = new Uint8Array(13);
    const view = new DataView(ihdr.buffer);
    view.setUint32(0, this.width);
    view.setUint32(4, this.height);
    ihdr[8] = 8; // bit depth
    ihdr[9] = 2; // color type: RGB
    // compression, filter method and interlace stay 0: deflate, adaptive filters, no interlace
    const head = pngChunk('IHDR', ihdr);
    const out = new Uint8Array(SIGNATURE.length + head.length);
    out.set(SIGNATURE);
    out.set(head, SIGNATURE.length);
    await this.#sink(out);
  }

  /** Sends the compressed bytes as IDAT chunks of `chunkBytes` (all of them when `all`). */
  async #flush(all: boolean): Promise<void> {
    while (this.#pendingBytes >= this.#chunkBytes || (all && this.#pendingBytes > 0)) {
      const size = Math.min(this.#chunkBytes, this.#pendingBytes);
      const data = new Uint8Array(size);
      let filled = 0;
      while (filled < size) {
        const head = this.#pending[0]!;
        const take = Math.min(head.length, size - filled);
        data.set(head.subarray(0, take), filled);
        filled += take;
        if (take === head.length) this.#pending.shift();
        else this.#pending[0] = head.subarray(take);
      }
      this.#pendingBytes -= size;
      const start = this.#now();
      await this.#sink(pngChunk('IDAT', data));
      this.#sinkMs += this.#now() - start;
    }
  }
}
