/**
 * "Export data": the per-pixel channels as little-endian float32, W×H×2 interleaved `[count, class]`, rows
 * from the top. count follows the pixel contract (−1: did not escape); class 0 escaped, 1 bounded (for root
 * finders the root's index, −1 none).
 */

const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/** Float32 values as little-endian bytes whatever the platform's byte order. */
export function float32LE(values: Float32Array): Uint8Array {
  if (LITTLE_ENDIAN) return new Uint8Array(values.buffer, values.byteOffset, values.byteLength);
  const out = new Uint8Array(values.length * 4);
  const view = new DataView(out.buffer);
  for (let k = 0; k < values.length; k++) view.setFloat32(k * 4, values[k]!, true);
  return out;
}

/**
 * Packs the renderer's `[count, class, nu, trap]` rows (from the top) into the export layout. Throws when
 * the buffer does not hold W×H×4 values: a size mismatch would shear every row.
 */
export function packCountClass(channels: Float32Array, width: number, height: number): Uint8Array {
  const pixels = width * height;
  if (channels.length !== pixels * 4) {
    throw new Error(
      `raw channels: expected ${pixels * 4} values for ${width}×${height}, got ${channels.length}`,
    );
  }
  const out = new Float32Array(pixels * 2);
  for (let p = 0; p < pixels; p++) {
    out[2 * p] = channels[4 * p]!;
    out[2 * p + 1] = channels[4 * p + 1]!;
  }
  return float32LE(out);
}

/** Reads an export back: `[count, class]` of pixel (i, j). The inverse the tests and tools use. */
export function unpackCountClass(
  bytes: Uint8Array,
  width: number,
  height: number,
): { count: Float32Array; cls: Float32Array } {
  if (bytes.byteLength !== width * height * 8) {
    throw new Error(
      `raw export: expected ${width * height * 8} bytes for ${width}×${height}, got ${bytes.byteLength}`,
    );
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const count = new Float32Array(width * height);
  const cls = new Float32Array(width * height);
  for (let p = 0; p < width * height; p++) {
    count[p] = view.getFloat32(8 * p, true);
    cls[p] = view.getFloat32(8 * p + 4, true);
  }
  return { count, cls };
}

/** The part of a `Renderer` raw export needs. */
export interface RawChannelRenderer<Spec, Stats> {
  renderRaw(spec: Spec): Promise<{ pixels: Float32Array; stats: Stats }>;
}

/** Renders a scene's raw channels and packs them for "Export data". */
export async function exportRaw<Spec extends { width: number; height: number }, Stats>(
  renderer: RawChannelRenderer<Spec, Stats>,
  spec: Spec,
): Promise<{ bytes: Uint8Array; stats: Stats }> {
  const { pixels, stats } = await renderer.renderRaw(spec);
  return { bytes: packCountClass(pixels, spec.width, spec.height), stats };
}
