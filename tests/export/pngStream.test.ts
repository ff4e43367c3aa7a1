import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32 as nodeCrc32 } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { crc32, PngStream } from '../../src/export/pngStream.ts';
import { decodePng, readPngFile } from '../support/pngFile.ts';

/** RGBA rows from the top whose colors encode their pixel, with smooth areas and sharp steps. */
function image(width: number, height: number): Uint8Array {
  const out = new Uint8Array(width * height * 4);
  for (let j = 0; j < height; j++)
    for (let i = 0; i < width; i++) {
      const o = 4 * (j * width + i);
      out[o] = (i * 7 + j) & 0xff;
      out[o + 1] = (j * 13) & 0xff;
      out[o + 2] = (i ^ j) & 0xff;
      out[o + 3] = 255;
    }
  return out;
}

/** Encodes `rgba` fed in bands of the given heights; the file's pieces as the sink saw them. */
async function encode(
  width: number,
  height: number,
  rgba: Uint8Array,
  bands: readonly number[],
  opts: ConstructorParameters<typeof PngStream>[3] = {},
): Promise<Uint8Array[]> {
  const pieces: Uint8Array[] = [];
  const png = new PngStream(width, height, (bytes) => void pieces.push(bytes), opts);
  let row = 0;
  for (const rows of bands) {
    await png.writeRows(rgba.subarray(row * width * 4, (row + rows) * width * 4));
    row += rows;
  }
  await png.end();
  return pieces;
}

const join8 = (pieces: readonly Uint8Array[]) => Buffer.concat(pieces.map((p) => Buffer.from(p)));

describe('streaming PNG encoder', () => {
  it('computes the CRC-32 PNG uses', () => {
    const bytes = new TextEncoder().encode('IEND');
    expect(crc32(bytes)).toBe(0xae426082);
    const data = image(37, 5);
    expect(crc32(data.subarray(0, 100), data.subarray(100))).toBe(nodeCrc32(data));
  });

  it.each(['native', 'fflate'] as const)(
    'writes a PNG that an independent decoder reads back exactly, whatever the bands (%s deflate)',
    async (deflater) => {
      const [width, height] = [173, 61];
      const rgba = image(width, height);
      for (const bands of [[61], [1, 20, 40], [7, 7, 7, 7, 7, 7, 7, 7, 5]]) {
        const file = join8(
          await encode(width, height, rgba, bands, { sliceBytes: 2000, chunkBytes: 1024, deflater }),
        );
        const png = decodePng(file);
        expect([png.width, png.height, png.channels]).toEqual([width, height, 3]);
        expect(Buffer.from(png.rgba).equals(Buffer.from(rgba))).toBe(true);
        expect(png.idatChunks).toBeGreaterThan(1);
      }
    },
  );

  it('sends the file in pieces no larger than a chunk, so nothing holds the whole image', async () => {
    const [width, height] = [512, 256];
    let seed = 12345;
    // xorshift noise: no filter or deflate makes it much smaller
    const rgba = new Uint8Array(width * height * 4).map(() => {
      seed ^= seed << 13;
      seed ^= seed >>> 17;
      seed ^= seed << 5;
      return seed >>> 24;
    });
    const pieces = await encode(width, height, rgba, [64, 64, 64, 64], {
      level: 1,
      chunkBytes: 16 << 10,
      sliceBytes: 32 << 10,
    });
    expect(pieces.length).toBeGreaterThan(20);
    expect(Math.max(...pieces.map((p) => p.length))).toBeLessThanOrEqual((16 << 10) + 12);
    const dir = mkdtempSync(join(tmpdir(), 'png-stream-'));
    try {
      const path = join(dir, 'noise.png');
      writeFileSync(path, join8(pieces));
      let checksum = 0;
      const info = await readPngFile(path, (j, row) => {
        if (j === 100) checksum = nodeCrc32(row);
      });
      expect([info.width, info.height]).toEqual([width, height]);
      const row100 = new Uint8Array(width * 3);
      for (let i = 0; i < width; i++)
        row100.set(rgba.subarray(4 * (100 * width + i), 4 * (100 * width + i) + 3), 3 * i);
      expect(checksum).toBe(nodeCrc32(row100));
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('reports a consumer that fails, and stops', async () => {
    for (const deflater of ['native', 'fflate'] as const) {
      let calls = 0;
      const png = new PngStream(
        300,
        300,
        () => {
          if (++calls === 3) throw new Error('disk full');
        },
        { deflater, chunkBytes: 1024, sliceBytes: 4000 },
      );
      const noise = new Uint8Array(300 * 300 * 4).map((_, k) => (k * k * 31) >>> 3);
      await expect(png.writeRows(noise)).rejects.toThrow('disk full');
      expect(calls).toBe(3);
    }
  });

  it('pauses between slices of a band', async () => {
    let pauses = 0;
    await encode(100, 100, image(100, 100), [100], { sliceBytes: 3030, pause: async () => void pauses++ });
    // 3030 bytes hold 10 filtered rows of 301 bytes: 10 slices, a pause after each but the last
    expect(pauses).toBe(9);
  });

  it('sizes its slices by how long they take, not counting a slow sink', async () => {
    const [width, height] = [1000, 800];
    const rowOut = 1 + 3 * width;
    const rgba = image(width, height);
    for (const [bytesPerMs, sinkMs, expectedRows] of [
      // 8 ms at 10 kB/ms: 80 kB, 26 rows of 3001 bytes
      [10_000, 0, 26],
      // a sink that takes 50 ms a chunk is waited for, not counted
      [10_000, 50, 26],
      // 8 ms at 1 kB/ms is 8 kB: held at the smallest slice, 16 kB (5 rows)
      [1_000, 0, 5],
    ] as const) {
      let waited = 0;
      const slices: number[] = [];
      let last = 0;
      const png: PngStream = new PngStream(
        width,
        height,
        () => {
          waited += sinkMs;
        },
        {
          deflater: 'fflate',
          level: 1,
          chunkBytes: 4 << 10,
          // a slice's cost is its filtered bytes at this speed; the sink's time is added on top
          now: () => (png.rows * rowOut) / bytesPerMs + waited,
          pause: async () => {
            slices.push(png.rows - last);
            last = png.rows;
          },
        },
      );
      await png.writeRows(rgba);
      await png.end();
      // the first slice, untimed, is 64 kB (21 rows); from the second on, each takes about 8 ms
      expect(slices[0]).toBe(21);
      expect(new Set(slices.slice(1, -1))).toEqual(new Set([expectedRows]));
    }
  });

  it('refuses rows that do not fit the image, by what is wrong', async () => {
    const png = new PngStream(4, 2, () => undefined);
    await expect(png.writeRows(new Uint8Array(15))).rejects.toThrow(
      '15 bytes is not a whole number of 4-pixel rows',
    );
    await expect(png.writeRows(new Uint8Array(48))).rejects.toThrow('3 rows written, the image has 2');
    await png.writeRows(new Uint8Array(16));
    await expect(png.end()).rejects.toThrow('ended after 1 of 2 rows');
    expect(() => new PngStream(0, 2, () => undefined)).toThrow('PNG width: expected an integer from 1');
  });

  it('the reader refuses a file cut short or with a damaged chunk', async () => {
    const file = join8(await encode(50, 40, image(50, 40), [40], { chunkBytes: 1024 }));
    expect(() => decodePng(file.subarray(0, file.length - 12))).toThrow('no IEND chunk');
    const damaged = Buffer.from(file);
    damaged[50] = damaged[50]! ^ 0xff;
    expect(() => decodePng(damaged)).toThrow('bad CRC in a IDAT chunk');
  });
});
