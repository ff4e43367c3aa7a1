import { expect, test } from '@playwright/test';
import { callRender, caseDocument, float32s, openRenderPage } from './renderPageClient.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { multibrotCase } from '../tests/support/multibrotCases.ts';

/**
 * The GPU float32 deltas of the multibrots with their own BLA tables (A = p·Z^(p−1)), WebGL2 in SwiftShader,
 * against the MPFR ground truth of `tests/fixtures/multibrot-reference.json`: z³ + c at 1e-30 (extended-exponent
 * deltas) and z⁴ + c at 1e-20 (plain float32 deltas). Forced `perturbation`: on software GL, auto would run the
 * deltas on the CPU.
 */
for (const id of ['multibrot3-1e-30', 'multibrot4-1e-20']) {
  test(`GPU float32 deltas with BLA: ${id} matches the MPFR reference`, async ({ page }) => {
    test.setTimeout(300_000);
    await openRenderPage(page);
    const c = multibrotCase(id);
    const out = await callRender(page, 'channels', caseDocument(c, { power: c.power }), {
      precision: 'perturbation',
    });
    if (!out.ok) throw new Error(out.error);
    expect(out.precision).toBe('perturbation');
    expect(out.deep!.blaLevels).toBeGreaterThan(5);
    const ch = float32s(out.base64);
    const m = compareCounts(c.samples, (s) => ch[(s.j * c.width + s.i) * 4]!);
    expect(m.stable).toBeGreaterThan(100);
    expect(m.flips).toBe(0);
    expect(m.exact).toBeGreaterThanOrEqual(0.95);
    expect(m.within1).toBeGreaterThanOrEqual(0.99);
  });
}
