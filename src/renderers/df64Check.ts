/**
 * The verdict of the df64 self-test on a WebGPU adapter (`webgpu/df64SelfTest.ts`): WGSL gives no `precise`
 * and no promise that a compiler keeps the error-free transforms of float-float arithmetic exact, so WebGPU
 * draws a df64 view only where the adapter computed them bit for bit. The verdict is kept in memory and in
 * localStorage under the adapter's name, like `auto`'s measurement (`backendMeasure.ts`): a leaf module, so
 * the dispatcher, the view and the self-test share it without loading one another.
 */
export type Df64Check =
  | { readonly passed: true }
  | {
      readonly passed: false;
      /** the operation whose result differed first (`twoSum`, `twoProd`, …) */
      readonly failed: string;
      /** what it gave and what it should have, for the message */
      readonly detail: string;
    };

export const DF64_CHECK_KEY = 'chaos:webgpu-df64';

interface Stored {
  readonly key: string;
  readonly check: Df64Check;
}

const known = new Map<string, Df64Check>();

/** The verdict on the adapter named `key`: this page's, else the kept one, else undefined (not run). */
export function storedDf64Check(key: string): Df64Check | undefined {
  const here = known.get(key);
  if (here) return here;
  try {
    const value = JSON.parse(localStorage.getItem(DF64_CHECK_KEY) ?? 'null') as Partial<Stored> | null;
    const check = value?.check as Partial<{ passed: unknown; failed: unknown; detail: unknown }> | undefined;
    if (value?.key !== key || !check) return undefined;
    if (check.passed === true) return { passed: true };
    if (check.passed !== false || typeof check.failed !== 'string') return undefined;
    return {
      passed: false,
      failed: check.failed,
      detail: typeof check.detail === 'string' ? check.detail : '',
    };
  } catch {
    return undefined; // storage refused or a stale shape: tested again
  }
}

export function storeDf64Check(key: string, check: Df64Check): void {
  known.set(key, check);
  try {
    localStorage.setItem(DF64_CHECK_KEY, JSON.stringify({ key, check } satisfies Stored));
  } catch {
    // without storage the next page tests again
  }
}

/** Why a forced `webgpu` does not draw a df64 view on an adapter that failed the self-test. */
export function df64Refusal(check: Extract<Df64Check, { passed: false }>): string {
  const detail = check.detail ? ` (${check.detail})` : '';
  return (
    `webgpu failed its df64 self-test on this adapter: ${check.failed} was not exact${detail}, so its ` +
    'compiler does not keep float-float arithmetic; use backend webgl2 or auto, or precision f32 or perturbation'
  );
}
