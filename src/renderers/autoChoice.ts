import type { Df64Check } from './df64Check.ts';
import { autoBackend, type AutoChoice } from './dispatch.ts';

/**
 * What `auto` picks on this device from its measurement (`backendProbe.ts`, loaded here only, and loading
 * neither renderer); a failed measurement leaves WebGL2, with its reason.
 */
export function measuredAuto(): Promise<AutoChoice> {
  return import('./backendProbe.ts')
    .then((probe) => probe.measureBackends())
    .then(autoBackend, (error: unknown) => {
      console.error('backend measurement failed', error);
      return { backend: 'webgl2', reason: 'auto: webgl2, the measurement failed' } as const;
    });
}

/**
 * The df64 self-test's verdict on the adapter WebGPU draws with (`webgpu/df64SelfTest.ts`, loaded here
 * only, for a df64 view `df64CheckWanted` names); undefined without an adapter, or where the test could not
 * run (a forced `webgpu` then finds out when its renderer runs it, `auto` keeps WebGL2).
 */
export function df64Verdict(): Promise<Df64Check | undefined> {
  return import('./webgpu/df64SelfTest.ts')
    .then((test) => test.checkedDf64())
    .catch((error: unknown) => {
      console.error('df64 self-test failed to run', error);
      return undefined;
    });
}
