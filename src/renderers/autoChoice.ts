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
