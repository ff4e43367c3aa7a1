import { describe, expect, it } from 'vitest';
import { exportRaw, float32LE, packCountClass, unpackCountClass } from '../../src/export/raw.ts';

/** A 3×2 channel image whose values encode their pixel: count = 10·j + i, class = i + j odd, nu/trap noise. */
function channels(width: number, height: number): Float32Array {
  const out = new Float32Array(width * height * 4);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const p = j * width + i;
      out.set([i === 2 && j === 1 ? -1 : 10 * j + i, (i + j) % 2, 0.25 + p, 100 + p], 4 * p);
    }
  }
  return out;
}

describe('raw export packing', () => {
  it('writes W×H×2 little-endian float32 [count, class], rows from the top', () => {
    const bytes = packCountClass(channels(3, 2), 3, 2);
    expect(bytes.byteLength).toBe(3 * 2 * 2 * 4);
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const read = (i: number, j: number) => [
      view.getFloat32(8 * (j * 3 + i), true),
      view.getFloat32(8 * (j * 3 + i) + 4, true),
    ];
    expect(read(0, 0)).toEqual([0, 0]);
    expect(read(1, 0)).toEqual([1, 1]);
    expect(read(0, 1)).toEqual([10, 1]);
    expect(read(2, 1)).toEqual([-1, 1]);
    // The first 4 bytes are 0.0 and bytes 8..11 are 1.0f (0x3f800000) in little-endian order.
    expect([...bytes.subarray(8, 12)]).toEqual([0x00, 0x00, 0x80, 0x3f]);
  });

  it('round-trips through unpackCountClass', () => {
    const { count, cls } = unpackCountClass(packCountClass(channels(3, 2), 3, 2), 3, 2);
    expect([...count]).toEqual([0, 1, 2, 10, 11, -1]);
    expect([...cls]).toEqual([0, 1, 0, 1, 0, 1]);
  });

  it('rejects buffers of the wrong size instead of shearing rows', () => {
    expect(() => packCountClass(new Float32Array(20), 3, 2)).toThrow(
      'raw channels: expected 24 values for 3×2, got 20',
    );
    expect(() => unpackCountClass(new Uint8Array(40), 3, 2)).toThrow(
      'raw export: expected 48 bytes for 3×2, got 40',
    );
  });

  it('float32LE keeps values exactly, including -1 and large counts', () => {
    const values = new Float32Array([-1, 0, 16777216, 0.1]);
    const view = new DataView(float32LE(values).buffer);
    expect([0, 1, 2, 3].map((k) => view.getFloat32(4 * k, true))).toEqual([...values]);
  });

  it('exportRaw packs what the renderer returns at the spec size', async () => {
    const renderer = { renderRaw: async () => ({ pixels: channels(3, 2), stats: { ms: 1 } }) };
    const { bytes, stats } = await exportRaw(renderer, { width: 3, height: 2 });
    expect(stats).toEqual({ ms: 1 });
    expect(unpackCountClass(bytes, 3, 2).count[5]).toBe(-1);
  });
});
