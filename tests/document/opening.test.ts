import { describe, expect, it } from 'vitest';
import { readSlot, slotRecord, type SavedSlot } from '../../src/document/autosave.ts';
import { defaultDocument } from '../../src/document/document.ts';
import { chooseOpening } from '../../src/document/opening.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';

function withIterations(n: number): ChaosDocument {
  const doc = defaultDocument();
  const first = doc.keyframes[0]!;
  return { ...doc, keyframes: [{ ...first, fractal: { ...first.fractal, iterations: n } }] };
}

let clock = 1000;
function saved(id: string, iterations: number, lineage = id): SavedSlot {
  return { ...readSlot(slotRecord(id, lineage, withIterations(iterations))), savedAt: clock-- };
}

const iterations = (doc: ChaosDocument | undefined) => doc?.keyframes[0]!.fractal.iterations;
const none = new Set<string>();

describe('what a tab opens', () => {
  // most recent first, as the store lists them
  const slots = [saved('b', 20), saved('a', 10)];

  it('after a browser restart: the most recent document, in its own slot', () => {
    const c = chooseOpening({ reloaded: false, slots, held: none });
    expect(c).toMatchObject({ kind: 'resume', slot: 'b', lineage: 'b', stored: true });
    expect(iterations(c.doc)).toBe(20);
  });

  it('while another tab works on it: a copy in a new slot of the same lineage', () => {
    const c = chooseOpening({ reloaded: false, slots, held: new Set(['b']) });
    expect(c.kind).toBe('copy');
    expect(c.slot).not.toBe('b');
    expect(c.lineage).toBe('b');
    expect(c.stored).toBe(false);
    expect(iterations(c.doc)).toBe(20);
  });

  it('a reloaded tab: its own slot, not the most recent one', () => {
    const c = chooseOpening({ reloaded: true, tabSlot: 'a', slots, held: new Set(['a', 'b']) });
    expect(c).toMatchObject({ kind: 'reload', slot: 'a' });
    expect(iterations(c.doc)).toBe(10);
  });

  it('a link: a new slot, naming the work it displaces', () => {
    const c = chooseOpening({ linked: withIterations(5), reloaded: false, tabSlot: 'a', slots, held: none });
    expect(c.kind).toBe('link');
    expect([c.slot === 'a', c.slot === 'b', c.lineage === c.slot]).toEqual([false, false, true]);
    expect(c.previous?.id).toBe('b');
    expect(iterations(c.doc)).toBe(5);
  });

  it("a reload carrying the tab's own address: the tab's slot, even when the address trails it", () => {
    const c = chooseOpening({ linked: withIterations(9), reloaded: true, tabSlot: 'a', slots, held: none });
    expect(c).toMatchObject({ kind: 'reload', slot: 'a' });
    expect(iterations(c.doc)).toBe(10);
  });

  it("a link equal to the tab's own document: the same slot", () => {
    const linked = withIterations(10);
    const c = chooseOpening({ linked, reloaded: false, tabSlot: 'a', slots, held: none });
    expect(c).toMatchObject({ kind: 'reload', slot: 'a' });
    expect(c.doc).toBe(linked); // already open: nothing to load again
  });

  it('nothing saved: the default document in a new slot', () => {
    const c = chooseOpening({ reloaded: false, slots: [], held: none });
    expect(c).toMatchObject({ kind: 'new', doc: undefined, stored: false });
  });

  it('a damaged most recent slot is reported and the next readable one opens', () => {
    const bad = { ...saved('x', 1), parsed: { ok: false as const, errors: ['autosave: version: …'] } };
    const c = chooseOpening({ reloaded: false, slots: [bad, ...slots], held: none });
    expect(c.damaged?.parsed.errors).toEqual(['autosave: version: …']);
    expect(c).toMatchObject({ kind: 'resume', slot: 'b' });
  });
});
