/// <reference lib="webworker" />
import type { GMPFunctions } from 'gmp-wasm';
import { loadGmpTimed } from '../tests/support/gmp.ts';
import { runTask, type BenchMessage, type LoadResult } from './orbitTask.ts';

/**
 * The browser half of `bench/orbit.ts`: orbits timed inside a module Worker, where the app computes them.
 * gmp-wasm is imported dynamically, as the app would, so its load and instantiate time is measured too.
 */
const scope = self as unknown as DedicatedWorkerGlobalScope;
let gmp: GMPFunctions | undefined;

scope.onmessage = async (event: MessageEvent<BenchMessage>) => {
  const message = event.data;
  try {
    if (message.kind === 'load') {
      const { binding, ...load } = await loadGmpTimed();
      gmp = binding;
      scope.postMessage(load satisfies LoadResult);
    } else scope.postMessage(runTask(gmp, message.task));
  } catch (error) {
    scope.postMessage({ error: error instanceof Error ? error.message : String(error) });
  }
};
