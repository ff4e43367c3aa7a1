import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { fractals } from '../../src/registry/registry.ts';

const ROOT = resolve(import.meta.dirname, '../..');

/** Folders that draw whatever fractal a scene spec names, so they must name none (the plugins do). */
const NEUTRAL = ['src/precision', 'src/scene', 'src/renderers', 'src/shaders/deep'];

function sources(dir: string): string[] {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) return sources(path);
    return /\.(ts|glsl|wgsl)$/.test(name) ? [path] : [];
  });
}

/**
 * Ids that are everyday words too (the BLA tables are trees): those, and their labels, count only as
 * string literals there.
 */
const ORDINARY = new Set(['tree']);

const escape = (word: string): string => word.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');

/** Every registered fractal's id and label, as a word (case-sensitive) or a string literal. */
function fractalNames(): RegExp {
  const words: string[] = [];
  const literals: string[] = [];
  for (const plugin of fractals.all()) {
    const names = [plugin.id, plugin.label];
    (ORDINARY.has(plugin.id) ? literals : words).push(...names.map(escape));
  }
  const quoted = [...words, ...literals].join('|');
  return new RegExp(`\\b(${words.join('|')})\\b|['"\`](${quoted})['"\`]`);
}

describe('fractal-neutral code', () => {
  it('names no fractal in precision/, scene/, renderers/ or the deep shaders, code or comments', () => {
    const names = fractalNames();
    const found: string[] = [];
    for (const folder of NEUTRAL) {
      for (const file of sources(join(ROOT, folder))) {
        readFileSync(file, 'utf8')
          .split('\n')
          .forEach((line, k) => {
            const hit = names.exec(line);
            if (hit) found.push(`${relative(ROOT, file)}:${k + 1}: ${hit[0]}`);
          });
      }
    }
    expect(found).toEqual([]);
  });

  it('would see a fractal named there', () => {
    expect(fractalNames().test("if (plan.type === 'mandelbrot')")).toBe(true);
    expect(fractalNames().test('// the Julia parameter')).toBe(true);
    expect(fractalNames().test("case 'tree':")).toBe(true);
    expect(fractalNames().test('// the dynamical plane, a BLA tree')).toBe(false);
  });
});
