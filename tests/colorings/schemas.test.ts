import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { escapeColorings } from '../../src/colorings/index.ts';
import { colorings } from '../../src/registry/registry.ts';

const DEFAULTS: Record<string, Record<string, unknown>> = {
  smooth: { type: 'smooth', palette: 'classic', density: 1, fit: 'view', offset: 0, interior: '#000000' },
  iterative: { type: 'iterative', color: '#ffb347', inkblot: false, curve: 'linear' },
  monochromatic: { type: 'monochromatic', color: '#2f7dd1', interior: '#000000', curve: 'sqrt' },
  dichromatic: { type: 'dichromatic', from: '#0b1d51', to: '#ffd166', interior: '#000000', curve: 'sqrt' },
  trichromatic: {
    type: 'trichromatic',
    first: '#03071e',
    second: '#d00000',
    third: '#ffba08',
    interior: '#000000',
    curve: 'sqrt',
  },
  orbitTrap: { type: 'orbitTrap', palette: 'electric', density: 1.5, offset: 0 },
  random: { type: 'random', seed: 1, by: 'pixel', grayscale: false, interior: '#000000' },
  root: { type: 'root', hueOffset: 0, saturation: 0.75, shading: 0.05, smooth: true, noRoot: '#000000' },
};

function shaderErrors(shader: Record<string, unknown>): string[] {
  const result = parseDocument({ keyframes: [{ shader }] });
  return result.ok ? [] : result.errors;
}

describe('coloring schemas', () => {
  it('registers every escape coloring', () => {
    expect(escapeColorings.map((c) => c.id).sort()).toEqual(Object.keys(DEFAULTS).sort());
    for (const coloring of escapeColorings) expect(colorings.get(coloring.id)).toBe(coloring);
  });

  for (const coloring of escapeColorings) {
    describe(coloring.id, () => {
      it('defaults every field', () => {
        expect(coloring.schema.parse({ type: coloring.id })).toEqual(DEFAULTS[coloring.id]);
        const parsed = parseDocument({ keyframes: [{ shader: { type: coloring.id } }] });
        expect(parsed.ok && parsed.doc.keyframes[0]!.shader).toEqual(DEFAULTS[coloring.id]);
      });

      it('gives every parameter an interpolation kind', () => {
        const fields = Object.keys(DEFAULTS[coloring.id]!).filter((k) => k !== 'type');
        expect(Object.keys(coloring.interpolation).sort()).toEqual(fields.sort());
      });

      it('rejects unknown fields by name', () => {
        expect(shaderErrors({ type: coloring.id, glow: 1 })).toEqual([
          'keyframes[0].shader: unknown field "glow"',
        ]);
      });

      it('rejects a wrong type for each field, naming the field', () => {
        for (const field of Object.keys(DEFAULTS[coloring.id]!).filter((k) => k !== 'type')) {
          const errors = shaderErrors({ type: coloring.id, [field]: { bad: true } });
          expect(errors).toHaveLength(1);
          expect(errors[0]).toMatch(new RegExp(`^keyframes\\[0\\]\\.shader\\.${field}: expected `));
        }
      });

      it('survives a round trip through JSON', () => {
        const parsed = parseDocument({ keyframes: [{ shader: { type: coloring.id } }] });
        expect(parsed.ok).toBe(true);
        if (!parsed.ok) return;
        const again = parseDocument(JSON.parse(JSON.stringify(parsed.doc)));
        expect(again.ok && again.doc.keyframes[0]!.shader).toEqual(parsed.doc.keyframes[0]!.shader);
      });
    });
  }

  it('states the contract messages for bad values', () => {
    expect(shaderErrors({ type: 'iterative', color: 'orange' })).toEqual([
      'keyframes[0].shader.color: expected a color like "#ff8800"',
    ]);
    expect(shaderErrors({ type: 'dichromatic', to: '#12345' })).toEqual([
      'keyframes[0].shader.to: expected a color like "#ff8800"',
    ]);
    expect(shaderErrors({ type: 'monochromatic', curve: 'cubic' })).toEqual([
      'keyframes[0].shader.curve: expected one of "linear", "sqrt", "log"',
    ]);
    expect(shaderErrors({ type: 'random', seed: -1 })).toEqual([
      'keyframes[0].shader.seed: expected an integer ≥ 0',
    ]);
    expect(shaderErrors({ type: 'random', seed: 1.5 })).toEqual([
      'keyframes[0].shader.seed: expected an integer ≥ 0',
    ]);
    expect(shaderErrors({ type: 'random', seed: 2 ** 31 })).toEqual([
      'keyframes[0].shader.seed: expected an integer ≤ 2147483647',
    ]);
    expect(shaderErrors({ type: 'random', by: 'row' })).toEqual([
      'keyframes[0].shader.by: expected one of "pixel", "count"',
    ]);
    expect(shaderErrors({ type: 'root', saturation: 2 })).toEqual([
      'keyframes[0].shader.saturation: expected a number ≥ 0 and ≤ 1',
    ]);
    expect(shaderErrors({ type: 'orbitTrap', density: 0 })).toEqual([
      'keyframes[0].shader.density: expected a number > 0 and ≤ 1000',
    ]);
    expect(shaderErrors({ type: 'orbitTrap', palette: 'neon' })[0]).toMatch(
      /^keyframes\[0\]\.shader\.palette: expected one of "classic", /,
    );
    expect(shaderErrors({ type: 'iterative', inkblot: 'yes' })[0]).toMatch(
      /^keyframes\[0\]\.shader\.inkblot: /,
    );
    expect(shaderErrors({ type: 'speckle' })[0]).toMatch(
      /^keyframes\[0\]\.shader\.type: unknown coloring "speckle"; expected one of /,
    );
  });

  it('asks for the trap channel only in the orbit trap', () => {
    for (const coloring of escapeColorings)
      expect(coloring.needs).toEqual(coloring.id === 'orbitTrap' ? ['trap'] : []);
  });
});
