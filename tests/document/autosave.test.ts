import { describe, expect, it } from 'vitest';
import { Autosaver, readSlot, slotRecord, type SlotRecord } from '../../src/document/autosave.ts';
import { defaultDocument, serializeDocument } from '../../src/document/document.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';

function withIterations(n: number): ChaosDocument {
  const doc = defaultDocument();
  const first = doc.keyframes[0]!;
  return { ...doc, keyframes: [{ ...first, fractal: { ...first.fractal, iterations: n } }] };
}

const iterationsIn = (record: SlotRecord) =>
  JSON.parse(record.text).keyframes[0].fractal.iterations as number;

/** A disk whose writes finish only when the test says so, recording how many ran at once. */
function slowDisk() {
  const written: SlotRecord[] = [];
  const finish: (() => void)[] = [];
  let running = 0;
  let most = 0;
  const save = (record: SlotRecord) =>
    new Promise<void>((resolve) => {
      running++;
      most = Math.max(most, running);
      finish.push(() => {
        running--;
        written.push(record);
        resolve();
      });
    });
  const settle = async () => {
    for (let i = 0; i < 5; i++) await Promise.resolve();
  };
  return { written, save, finishOne: () => finish.shift()?.(), settle, most: () => most };
}

describe('Autosaver', () => {
  it('starts writing a change at once, with no timer to wait for', async () => {
    const disk = slowDisk();
    const saver = new Autosaver(disk.save);
    saver.schedule('a', 'a', withIterations(11));
    await disk.settle(); // microtasks only: no timer has run
    disk.finishOne();
    await disk.settle();
    expect(disk.written.map(iterationsIn)).toEqual([11]);
  });

  it('writes one at a time, and only the newest document of each slot after a write', async () => {
    const disk = slowDisk();
    const saved: string[] = [];
    const saver = new Autosaver(disk.save, { onSaved: (r) => saved.push(r.id) });
    saver.schedule('a', 'a', withIterations(1));
    await disk.settle();
    for (const n of [2, 3, 4]) saver.schedule('a', 'a', withIterations(n));
    saver.schedule('b', 'a', withIterations(9)); // another slot's change is not dropped for slot a's
    const flushed = saver.flush();
    for (let i = 0; i < 3; i++) {
      disk.finishOne();
      await disk.settle();
    }
    await flushed;
    expect(disk.most()).toBe(1);
    expect(disk.written.map((r) => [r.id, iterationsIn(r)])).toEqual([
      ['a', 1],
      ['a', 4],
      ['b', 9],
    ]);
    expect(saved).toEqual(['a', 'a', 'b']);
  });

  it('reports a failed write and goes on with the next', async () => {
    const errors: unknown[] = [];
    const written: SlotRecord[] = [];
    let fail = true;
    const saver = new Autosaver(
      async (record) => {
        if (fail) {
          fail = false;
          throw new Error('disk full');
        }
        written.push(record);
      },
      { onError: (e) => errors.push(e) },
    );
    saver.schedule('a', 'a', withIterations(1));
    await saver.flush();
    saver.schedule('a', 'a', withIterations(2));
    await saver.flush();
    expect((errors[0] as Error).message).toBe('disk full');
    expect(written.map(iterationsIn)).toEqual([2]);
  });
});

describe('a slot read back', () => {
  it('holds the document it was written with', () => {
    const doc = withIterations(77);
    const back = readSlot(slotRecord('s', 'l', doc));
    expect(back.parsed.ok && serializeDocument(back.parsed.doc)).toBe(serializeDocument(doc));
  });

  it('is reported, not trusted, when damaged, naming the field', () => {
    const record = slotRecord('s', 'l', defaultDocument());
    const json = JSON.parse(record.text);
    json.keyframes[0].fractal.iterations = -4;
    const damaged = { ...record, text: JSON.stringify(json) };
    const back = readSlot(damaged);
    expect(back.parsed.ok).toBe(false);
    expect(!back.parsed.ok && back.parsed.errors.join('\n')).toMatch(/^autosave: .*iterations/m);
  });
});
