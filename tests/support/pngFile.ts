import { createReadStream } from 'node:fs';
import { crc32, createInflate, inflateSync } from 'node:zlib';

/**
 * An independent PNG reader for tests and benchmarks (Node's zlib and CRC-32, every filter type): checks the
 * signature, each chunk's CRC, IHDR, that the IDAT stream inflates to exactly one filtered row per image row,
 * and hands each decoded row to `onRow`. Files are streamed, so a multi-gigapixel PNG is read in constant
 * memory.
 */

export interface PngInfo {
  readonly width: number;
  readonly height: number;
  /** 3 (RGB) or 4 (RGBA) */
  readonly channels: number;
  readonly idatChunks: number;
  readonly bytes: number;
}

const SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

/** Undoes a row's filter in place; `prev` is the decoded row above (zeros for the first). */
function unfilter(type: number, row: Uint8Array, prev: Uint8Array, bpp: number): void {
  for (let k = 0; k < row.length; k++) {
    const a = k >= bpp ? row[k - bpp]! : 0;
    const b = prev[k]!;
    const c = k >= bpp ? prev[k - bpp]! : 0;
    let add: number;
    if (type === 0) add = 0;
    else if (type === 1) add = a;
    else if (type === 2) add = b;
    else if (type === 3) add = (a + b) >> 1;
    else if (type === 4) {
      const p = a + b - c;
      const pa = Math.abs(p - a);
      const pb = Math.abs(p - b);
      const pc = Math.abs(p - c);
      add = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
    } else throw new Error(`PNG: row filter ${type} does not exist`);
    row[k] = (row[k]! + add) & 0xff;
  }
}

/** Rebuilds rows from the inflated stream, whatever the sizes of the pieces it arrives in. */
class RowDecoder {
  readonly #stride: number;
  readonly #bpp: number;
  #buffer: Uint8Array;
  #filled = 0;
  #prev: Uint8Array;
  rows = 0;

  constructor(
    readonly width: number,
    readonly height: number,
    channels: number,
    readonly onRow: ((j: number, row: Uint8Array) => void) | undefined,
  ) {
    this.#bpp = channels;
    this.#stride = 1 + channels * width;
    this.#buffer = new Uint8Array(this.#stride);
    this.#prev = new Uint8Array(this.#stride - 1);
  }

  push(data: Uint8Array): void {
    let offset = 0;
    while (offset < data.length) {
      const take = Math.min(this.#stride - this.#filled, data.length - offset);
      this.#buffer.set(data.subarray(offset, offset + take), this.#filled);
      this.#filled += take;
      offset += take;
      if (this.#filled < this.#stride) continue;
      if (this.rows >= this.height) throw new Error(`PNG: more image data than ${this.height} rows`);
      const row = this.#buffer.slice(1);
      unfilter(this.#buffer[0]!, row, this.#prev, this.#bpp);
      this.onRow?.(this.rows, row);
      this.#prev = row;
      this.rows++;
      this.#filled = 0;
    }
  }

  finish(): void {
    if (this.rows !== this.height || this.#filled !== 0)
      throw new Error(
        `PNG: image data holds ${this.rows} rows (+${this.#filled} bytes), expected ${this.height}`,
      );
  }
}

/** Parses chunks from a byte stream; IDAT payloads go to `onIdat`. */
class ChunkReader {
  #buffer: Buffer<ArrayBufferLike> = Buffer.alloc(0);
  #signature = false;
  header: { width: number; height: number; channels: number } | undefined;
  idatChunks = 0;
  ended = false;
  bytes = 0;

  constructor(readonly onIdat: (data: Buffer) => void) {}

  push(data: Buffer): void {
    this.bytes += data.length;
    this.#buffer = this.#buffer.length ? Buffer.concat([this.#buffer, data]) : data;
    if (!this.#signature) {
      if (this.#buffer.length < 8) return;
      if (!this.#buffer.subarray(0, 8).equals(SIGNATURE)) throw new Error('PNG: bad signature');
      this.#signature = true;
      this.#buffer = this.#buffer.subarray(8);
    }
    while (this.#buffer.length >= 12) {
      const length = this.#buffer.readUInt32BE(0);
      if (this.#buffer.length < 12 + length) return;
      if (this.ended) throw new Error('PNG: data after IEND');
      const type = this.#buffer.toString('latin1', 4, 8);
      const body = this.#buffer.subarray(8, 8 + length);
      const crc = this.#buffer.readUInt32BE(8 + length);
      if (crc32(this.#buffer.subarray(4, 8 + length)) !== crc)
        throw new Error(`PNG: bad CRC in a ${type} chunk`);
      this.#chunk(type, body);
      this.#buffer = this.#buffer.subarray(12 + length);
    }
  }

  #chunk(type: string, body: Buffer): void {
    if (!this.header && type !== 'IHDR') throw new Error(`PNG: ${type} before IHDR`);
    if (type === 'IHDR') {
      const [depth, color, compression, filter, interlace] = body.subarray(8, 13);
      if (depth !== 8 || (color !== 2 && color !== 6) || compression || filter || interlace)
        throw new Error(
          `PNG: unsupported IHDR (depth ${depth}, color type ${color}, interlace ${interlace})`,
        );
      this.header = {
        width: body.readUInt32BE(0),
        height: body.readUInt32BE(4),
        channels: color === 2 ? 3 : 4,
      };
    } else if (type === 'IDAT') {
      this.idatChunks++;
      this.onIdat(body);
    } else if (type === 'IEND') this.ended = true;
  }

  finish(): void {
    if (!this.ended) throw new Error('PNG: no IEND chunk (the file is cut short)');
    if (this.#buffer.length) throw new Error('PNG: data after IEND');
  }
}

/** Reads and checks a PNG file chunk by chunk; `onRow` sees each decoded row (RGB or RGBA), from the top. */
export async function readPngFile(
  path: string,
  onRow?: (j: number, row: Uint8Array, info: { width: number; channels: number }) => void,
): Promise<PngInfo> {
  let rows: RowDecoder | undefined;
  const inflate = createInflate();
  const inflated = new Promise<void>((resolve, reject) => {
    inflate.on('data', (data: Buffer) => {
      try {
        rows!.push(data);
      } catch (error) {
        reject(error as Error);
        inflate.destroy();
      }
    });
    inflate.on('end', resolve);
    inflate.on('error', reject);
  });
  const chunks = new ChunkReader((data) => {
    if (!rows) {
      const h = chunks.header!;
      rows = new RowDecoder(h.width, h.height, h.channels, onRow && ((j, row) => onRow(j, row, h)));
    }
    // written synchronously: back-pressure comes from reading the file in pieces
    inflate.write(data);
  });
  for await (const piece of createReadStream(path, { highWaterMark: 4 << 20 })) {
    chunks.push(piece as Buffer);
    if (inflate.writableNeedDrain) await new Promise((resolve) => inflate.once('drain', resolve));
  }
  chunks.finish();
  inflate.end();
  await inflated;
  if (!rows) throw new Error('PNG: no IDAT chunk');
  rows.finish();
  const h = chunks.header!;
  return {
    width: h.width,
    height: h.height,
    channels: h.channels,
    idatChunks: chunks.idatChunks,
    bytes: chunks.bytes,
  };
}

/** Decodes a PNG held in memory to RGBA8 rows from the top (opaque alpha for RGB files). */
export function decodePng(bytes: Uint8Array): PngInfo & { readonly rgba: Uint8Array } {
  const idat: Buffer[] = [];
  const chunks = new ChunkReader((data) => idat.push(data));
  chunks.push(Buffer.from(bytes));
  chunks.finish();
  const h = chunks.header;
  if (!h || !idat.length) throw new Error('PNG: no image data');
  const rgba = new Uint8Array(h.width * h.height * 4);
  const rows = new RowDecoder(h.width, h.height, h.channels, (j, row) => {
    for (let i = 0; i < h.width; i++) {
      const o = 4 * (j * h.width + i);
      for (let c = 0; c < h.channels; c++) rgba[o + c] = row[h.channels * i + c]!;
      if (h.channels === 3) rgba[o + 3] = 255;
    }
  });
  rows.push(inflateSync(Buffer.concat(idat)));
  rows.finish();
  return { ...h, idatChunks: chunks.idatChunks, bytes: chunks.bytes, rgba };
}
