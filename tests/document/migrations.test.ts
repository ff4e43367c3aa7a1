import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseDocument, parseDocumentJson } from '../../src/document/document.ts';
import { MIGRATIONS } from '../../src/document/migrations.ts';
import { VERSION } from '../../src/document/schema.ts';

describe('migrations', () => {
  it('are numbered 1, 2, … up to the current version', () => {
    expect(MIGRATIONS.map((m) => m.version)).toEqual(Array.from({ length: VERSION }, (_, k) => k + 1));
  });

  it('load a version 0 document', () => {
    const result = parseDocumentJson(
      readFileSync(new URL('../fixtures/v0.chaos.json', import.meta.url), 'utf8'),
    );
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect(result.migratedFrom).toBe(0);
    expect(result.doc.settings).toMatchObject({ width: 800, height: 600 });
    const [keyframe] = result.doc.keyframes;
    expect(keyframe!.fractal).toMatchObject({ type: 'julia', c: [-0.4, 0.6], iterations: 300 });
    expect(keyframe!.render).toMatchObject({ center: ['0.1', '-0.2'], scale: '1.25' });
    expect(keyframe!.shader).toMatchObject({ type: 'smooth', palette: 'fire' });
  });
});

describe('migration 2 (palette fit)', () => {
  it('keeps the cycling mapping of version 1 keyframes, explicit or defaulted, and leaves others alone', () => {
    const result = parseDocument({
      version: 1,
      keyframes: [
        { shader: { type: 'smooth', palette: 'fire' } },
        { fractal: { type: 'julia' } },
        undefined,
        { shader: { type: 'iterative' } },
        { fractal: { type: 'koch' } },
      ],
    });
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect(result.migratedFrom).toBe(1);
    const shaders = result.doc.keyframes.map((k) => k.shader as Record<string, unknown>);
    expect(shaders[0]).toMatchObject({ type: 'smooth', palette: 'fire', fit: 'cycle' });
    expect(shaders[1]).toMatchObject({ type: 'smooth', fit: 'cycle' });
    expect(shaders[2]).toMatchObject({ type: 'smooth', fit: 'cycle' });
    expect(shaders[3]).toEqual(expect.not.objectContaining({ fit: expect.anything() }));
    expect(shaders[4]!.type).not.toBe('smooth');
  });

  it('gives new documents the fitted palette and round-trips both mappings', () => {
    const fresh = parseDocument({ keyframes: [{}, { shader: { type: 'smooth', fit: 'cycle' } }] });
    expect(fresh.ok).toBe(true);
    if (!fresh.ok) return;
    expect(fresh.doc.version).toBe(VERSION);
    expect(fresh.doc.keyframes.map((k) => (k.shader as { fit?: string }).fit)).toEqual(['view', 'cycle']);
    const again = parseDocumentJson(JSON.stringify(fresh.doc));
    expect(again.ok && again.doc).toEqual(fresh.doc);
  });

  it('rejects an unknown fit by field', () => {
    const bad = parseDocument({ keyframes: [{ shader: { type: 'smooth', fit: 'histogram' } }] });
    expect(bad.ok).toBe(false);
    if (bad.ok) return;
    expect(bad.errors.join('\n')).toMatch(/keyframes\[0\]\.shader\.fit: expected one of/);
  });
});

describe('migration 3 (auto iteration limit)', () => {
  it('keeps the fixed 1000 of version 2 keyframes that left the limit out, and every explicit value', () => {
    const result = parseDocument({
      version: 2,
      keyframes: [
        {},
        { fractal: { type: 'julia' } },
        { fractal: { type: 'mandelbrot', iterations: 3000 } },
        undefined,
        { fractal: { type: 'newton' } },
        { fractal: { type: 'mandelbulb' } },
      ],
    });
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect(result.migratedFrom).toBe(2);
    const limits = result.doc.keyframes.map((k) => (k.fractal as { iterations?: unknown }).iterations);
    // Newton keeps its 100 through migration 4; the 3D fractals' defaults did not change
    expect(limits).toEqual([1000, 1000, 3000, 1000, 100, 10]);
  });

  it('gives new keyframes auto, which round-trips beside a fixed limit', () => {
    const fresh = parseDocument({ keyframes: [{}, { fractal: { type: 'julia', iterations: 500 } }] });
    expect(fresh.ok).toBe(true);
    if (!fresh.ok) return;
    expect(fresh.doc.keyframes.map((k) => (k.fractal as { iterations?: unknown }).iterations)).toEqual([
      'auto',
      500,
    ]);
    const again = parseDocumentJson(JSON.stringify(fresh.doc));
    expect(again.ok && again.doc).toEqual(fresh.doc);
  });
});

describe('migration 4 (auto for Newton and formulas)', () => {
  const limits = (doc: { keyframes: readonly { fractal: unknown }[] }) =>
    doc.keyframes.map((k) => (k.fractal as { iterations?: unknown }).iterations);

  it('keeps the fixed limits version 3 Newton and formula keyframes meant by leaving it out, and every explicit one', () => {
    const result = parseDocument({
      version: 3,
      keyframes: [
        { fractal: { type: 'newton' } },
        { fractal: { type: 'formula', formula: '(abs(re(z)) + i*abs(im(z)))^2 + c' } },
        { fractal: { type: 'newton', iterations: 40 } },
        { fractal: { type: 'formula', iterations: 'auto' } },
        { fractal: { type: 'mandelbrot' } },
        {},
      ],
    });
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect(result.migratedFrom).toBe(3);
    // Mandelbrot's default was already auto in version 3: it stays so
    expect(limits(result.doc)).toEqual([100, 1000, 40, 'auto', 'auto', 'auto']);
  });

  it('carries a version 2 document through both steps: each fractal keeps the default of its time', () => {
    const result = parseDocument({
      version: 2,
      keyframes: [{ fractal: { type: 'newton' } }, { fractal: { type: 'formula' } }, {}],
    });
    expect(result.ok && limits(result.doc)).toEqual([100, 1000, 1000]);
  });

  it('gives new Newton and formula keyframes auto, which round-trips beside fixed limits', () => {
    const fresh = parseDocument({
      keyframes: [
        { fractal: { type: 'newton' } },
        { fractal: { type: 'formula', formula: 'conj(z)^2 + c' } },
        { fractal: { type: 'newton', iterations: 250 } },
        { fractal: { type: 'formula', iterations: 5000 } },
      ],
    });
    expect(fresh.ok).toBe(true);
    if (!fresh.ok) return;
    expect(fresh.doc.version).toBe(VERSION);
    expect(limits(fresh.doc)).toEqual(['auto', 'auto', 250, 5000]);
    const again = parseDocumentJson(JSON.stringify(fresh.doc));
    expect(again.ok && again.doc).toEqual(fresh.doc);
  });

  it('names the field of a bad limit, with its range', () => {
    const errors = (fractal: Record<string, unknown>) => {
      const bad = parseDocument({ keyframes: [{ fractal }] });
      return bad.ok ? [] : bad.errors;
    };
    expect(errors({ type: 'newton', iterations: 'many' })).toEqual([
      'keyframes[0].fractal.iterations: expected an integer ≥ 1 or "auto"',
    ]);
    expect(errors({ type: 'newton', iterations: 200_000 })).toEqual([
      'keyframes[0].fractal.iterations: expected an integer ≤ 100000',
    ]);
    expect(errors({ type: 'formula', iterations: 0 })).toEqual([
      'keyframes[0].fractal.iterations: expected an integer ≥ 1',
    ]);
    expect(errors({ type: 'formula', iterations: 2.5 })).toEqual([
      'keyframes[0].fractal.iterations: expected an integer ≥ 1 or "auto"',
    ]);
  });
});
