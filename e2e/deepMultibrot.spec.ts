import { expect, test } from '@playwright/test';
import { callRender, caseDocument, float32s, openRenderPage } from './renderPageClient.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { multibrotCase } from '../tests/support/multibrotCases.ts';

/**
 * The GPU float32 deltas of the multibrots with their own BLA tables (A = p·Z^(p−1)), in SwiftShader, against
 * the MPFR ground truth of `tests/fixtures/multibrot-reference.json`: on WebGL2 z³ + c at 1e-30
 * (extended-exponent deltas), and with CHAOS_E2E_LONG z⁴ + c at 1e-20 (plain float32 deltas) on both. Forced
 * `perturbation`: on software GL, auto would run the deltas on the CPU.
 */
// Each view takes minutes of software GPU (WebGPU's adapter more): CHAOS_E2E_LONG=1 adds the plain float32
// deltas' view on both backends; the CPU mirror of the float32 algorithm checks it in every run
const RUNS: readonly (readonly [string, 'webgl2' | 'webgpu'])[] = [
  ['multibrot3-1e-30', 'webgl2'],
  ...(process.env.CHAOS_E2E_LONG
    ? [['multibrot4-1e-20', 'webgl2'] as const, ['multibrot4-1e-20', 'webgpu'] as const]
    : []),
];

for (const [id, backend] of RUNS) {
  test(`GPU float32 deltas with BLA on ${backend}: ${id} matches the MPFR reference`, async ({ page }) => {
    test.setTimeout(400_000);
    await openRenderPage(page);
    const c = multibrotCase(id);
    const out = await callRender(page, 'channels', caseDocument(c, { power: c.power }), {
      backend,
      precision: 'perturbation',
    });
    if (!out.ok) throw new Error(out.error);
    expect([out.backend, out.precision]).toEqual([backend, 'perturbation']);
    expect(out.deep!.blaLevels).toBeGreaterThan(5);
    const ch = float32s(out.base64);
    const m = compareCounts(c.samples, (s) => ch[(s.j * c.width + s.i) * 4]!);
    expect(m.stable).toBeGreaterThan(100);
    expect(m.flips).toBe(0);
    expect(m.exact).toBeGreaterThanOrEqual(0.95);
    expect(m.within1).toBeGreaterThanOrEqual(0.99);
  });
}
