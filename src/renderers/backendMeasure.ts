import type { BackendMeasure } from './dispatch.ts';

/**
 * Where `auto`'s measurement (`backendProbe.ts`) is kept between pages: in localStorage, under the names of
 * the device it was taken on (the WebGL2 renderer and the WebGPU adapter).
 */
export const MEASURE_KEY = 'chaos:backend-measure';

interface Stored {
  readonly key: string;
  readonly measure: BackendMeasure;
}

/**
 * The kept measurement: of the device named `key`, or (no `key`) of the last device measured, which a page
 * draws its first frames with until it has checked the device's names.
 */
export function storedMeasure(key?: string): BackendMeasure | undefined {
  try {
    const value = JSON.parse(localStorage.getItem(MEASURE_KEY) ?? 'null') as Partial<Stored> | null;
    const m = value?.measure as
      Partial<{ webgl2Ms: unknown; webgpuMs: unknown; software: unknown }> | undefined;
    if ((key !== undefined && value?.key !== key) || !m) return undefined;
    if (m.software === true) return { software: true };
    if (typeof m.webgl2Ms !== 'number') return undefined;
    const webgpuMs = typeof m.webgpuMs === 'number' ? m.webgpuMs : undefined;
    return { software: false, webgl2Ms: m.webgl2Ms, webgpuMs };
  } catch {
    return undefined; // storage refused or a stale shape: measured again
  }
}

export function storeMeasure(key: string, measure: BackendMeasure): void {
  try {
    localStorage.setItem(MEASURE_KEY, JSON.stringify({ key, measure } satisfies Stored));
  } catch {
    // without storage the next page measures again
  }
}
