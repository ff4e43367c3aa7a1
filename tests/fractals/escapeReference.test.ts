import { describe, expect, it } from 'vitest';
import { caseReference, referenceCase } from '../support/referenceCases.ts';

describe.each(['pub-full', 'pub-julia'])('CPU reference against %s', (id) => {
  const ref = referenceCase(id);
  it('matches every stable sample exactly', () => {
    const count = caseReference(ref);
    const stable = ref.samples.filter((s) => s.stable);
    expect(stable.length).toBeGreaterThan(150);
    const wrong = stable.map((s) => ({ ...s, got: count(s.i, s.j) })).filter((s) => s.got !== s.count);
    expect(wrong).toEqual([]);
  });
});
