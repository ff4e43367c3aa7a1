/// <reference lib="webworker" />
import { referenceOrbit, type OrbitRequest } from '../precision/orbit/referenceOrbit.ts';

/**
 * Computes reference orbits off the main thread: a 1e-300 view's orbit takes BigInt arithmetic on ~1100-bit
 * numbers for every iteration, which would freeze the page. Arrays travel back transferred, not copied.
 */
export interface OrbitMessage {
  readonly id: number;
  readonly request: OrbitRequest;
}

const scope = self as unknown as DedicatedWorkerGlobalScope;

scope.onmessage = (event: MessageEvent<OrbitMessage>) => {
  const { id, request } = event.data;
  try {
    const orbit = referenceOrbit(request);
    const buffers = new Set<ArrayBufferLike>();
    for (const o of [orbit.main, orbit.rebase]) for (const a of [o.mx, o.my, o.e]) buffers.add(a.buffer);
    scope.postMessage({ id, orbit }, [...buffers] as ArrayBuffer[]);
  } catch (error) {
    scope.postMessage({ id, error: error instanceof Error ? error.message : String(error) });
  }
};
