import { describe, expect, it } from 'vitest';
import { chunkLibraries } from '../../src/shaders/library.ts';
import { colorings } from '../../src/registry/registry.ts';
import { gpuCombinations, programOf } from './scenePrograms.ts';

/** Code lines of a chunk (comments and blank lines dropped), to look for in a program. */
function codeLines(chunk: string): string[] {
  const text = chunkLibraries.glsl[chunk];
  if (text === undefined) throw new Error(`no chunk ${chunk}`);
  return text
    .split('\n')
    .map((l) => l.trim())
    .filter((l) => l && !l.startsWith('//'));
}

/** Feature code a Julia + smooth scene must not carry: root finding, orbit traps, ray marching. */
const FOREIGN = [
  /newton/i,
  /march/i,
  /ch\.trap\s*=/,
  /min\(ch\.trap/,
  /\bsdf|distanceEstimate/i,
  /f_roots?\b/,
];

describe('shader pruning', () => {
  const julia = programOf({ fractal: { type: 'julia' }, shader: { type: 'smooth' } });

  it('the Julia + smooth program lists only its own chunks', () => {
    expect(julia.chunks).toEqual([
      'common/header',
      'complex/math',
      'fractal/escapeLoop',
      'fractal/julia',
      'coloring/palette',
      'coloring/fit',
      'coloring/smooth',
      'method/complexPlot',
    ]);
    expect(julia.chunks.filter((c) => /newton|trap|march|distance|lighting|channel\//.test(c))).toEqual([]);
  });

  it('the Julia + smooth source has no Newton, orbit-trap or ray-march code', () => {
    for (const pattern of FOREIGN) expect(julia.source).not.toMatch(pattern);
    for (const chunk of ['channel/trapInit', 'channel/trapStep']) {
      for (const line of codeLines(chunk)) expect(julia.source).not.toContain(line);
    }
    // Nor any other coloring's code: exactly one coloring() and no hash, HSV or fraction helpers.
    expect(julia.source.match(/vec3 coloring\(/g)).toHaveLength(1);
    expect(julia.source).not.toMatch(/pcg|hsv2rgb|iterationFraction/);
  });

  it('every Newton chunk in the library stays out of the Julia program', () => {
    const names = Object.keys(chunkLibraries.glsl);
    const newtonChunks = names.filter((name) => /newton/i.test(name));
    // Lines only Newton chunks have (a uniform like f_iterations is shared by every fractal).
    const elsewhere = new Set(names.filter((n) => !newtonChunks.includes(n)).flatMap(codeLines));
    for (const chunk of newtonChunks) {
      expect(julia.chunks).not.toContain(chunk);
      const own = codeLines(chunk).filter((l) => l.length > 12 && !elsewhere.has(l));
      expect(own.length).toBeGreaterThan(0);
      for (const line of own) expect(julia.source).not.toContain(line);
    }
  });

  it('the orbit-trap program fills the trap slots inside the fractal loop, in color and raw output', () => {
    for (const output of ['color', 'raw'] as const) {
      const program = programOf({ fractal: { type: 'julia' }, shader: { type: 'orbitTrap' } }, output);
      const fractalBody = program.source.slice(program.source.indexOf('Channels fractal('));
      for (const chunk of ['channel/trapInit', 'channel/trapStep']) {
        for (const line of codeLines(chunk)) expect(fractalBody).toContain(line);
      }
      expect(program.source).not.toContain('#slot');
    }
    const color = programOf({ fractal: { type: 'julia' }, shader: { type: 'orbitTrap' } });
    expect(color.chunks).toContain('coloring/orbitTrap');
    // Julia tests z0 too, so the step runs once before the loop and once inside it.
    expect(color.source.match(/ch\.trap = min\(ch\.trap, sqrt\(r2\)\);/g)).toHaveLength(2);
  });

  it('the Mandelbrot interior shortcut is compiled out only when the orbit trap needs interior orbits', () => {
    const plain = programOf({ fractal: { type: 'mandelbrot' }, shader: { type: 'smooth' } });
    const trapped = programOf({ fractal: { type: 'mandelbrot' }, shader: { type: 'orbitTrap' } });
    expect(plain.source).toContain('#define F_INTERIOR_CHECK 1');
    expect(trapped.source).toContain('#define F_INTERIOR_CHECK 0');
    expect(plain.source).not.toMatch(/ch\.trap\s*=/);
  });

  it('each coloring brings its own chunk and helpers, and the raw program brings no coloring at all', () => {
    const helpers: Record<string, string[]> = {
      smooth: ['coloring/palette', 'coloring/fit'],
      orbitTrap: ['coloring/palette'],
      iterative: ['coloring/fraction'],
      monochromatic: ['coloring/fraction'],
      dichromatic: ['coloring/fraction'],
      trichromatic: ['coloring/fraction'],
      random: ['coloring/pcg'],
      root: ['coloring/hsv'],
    };
    for (const [id, needs] of Object.entries(helpers)) {
      const program = programOf({ fractal: { type: 'mandelbrot' }, shader: { type: id } });
      expect(program.chunks.filter((c) => c.startsWith('coloring/')).sort()).toEqual(
        [...needs, `coloring/${id}`].sort(),
      );
      expect(program.source.match(/vec3 coloring\(/g)).toHaveLength(1);
      const raw = programOf({ fractal: { type: 'mandelbrot' }, shader: { type: id } }, 'raw');
      expect(raw.chunks.filter((c) => c.startsWith('coloring/'))).toEqual([]);
      expect(raw.source).not.toContain('coloring(');
    }
    expect(Object.keys(helpers).sort()).toEqual(
      colorings
        .all()
        .filter((c) => c.appliesTo.includes('escape'))
        .map((c) => c.id)
        .sort(),
    );
  });

  it('only colorings that need the trap make any fractal run the trap slots', () => {
    const step = codeLines('channel/trapStep');
    for (const { name, keyframe } of gpuCombinations()) {
      const coloring = colorings.require((keyframe.shader as { type: string }).type);
      if (!coloring.appliesTo.includes('escape')) continue;
      const source = programOf(keyframe).source;
      expect(
        step.every((line) => source.includes(line)),
        name,
      ).toBe(coloring.needs.includes('trap'));
    }
  });
});
