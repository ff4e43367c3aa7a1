import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { documentScene } from '../../src/scene/sceneSpec.ts';
import { assemble } from '../../src/shaders/assemble.ts';
import { chunkLibraries } from '../../src/shaders/library.ts';

function scene(fractal: Record<string, unknown>, shader?: Record<string, unknown>) {
  const parsed = parseDocument({
    format: 'chaos',
    version: 1,
    settings: { width: 160, height: 90 },
    keyframes: [
      {
        fractal: { type: 'newton', ...fractal },
        render: { method: 'complexPlot', center: ['0', '0'], scale: '3' },
        ...(shader ? { shader } : {}),
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return documentScene(parsed.doc);
}

describe('newton scene', () => {
  it('takes the root coloring by default and assembles a program with only Newton code', () => {
    const spec = scene({});
    expect(spec.keyframe.shader.type).toBe('root');
    for (const output of ['color', 'raw'] as const) {
      const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program![output] });
      expect(program.chunks).toContain('fractal/newton');
      expect(program.chunks).not.toContain('fractal/mandelbrot');
      expect(program.source).toContain('#define F_ROOT_COUNT 3');
      expect(program.source).toContain('#define NEWTON_LOG2_MAX 5.7e+1');
      expect(program.source).not.toMatch(/ch\.trap = min\(ch\.trap/);
      expect(program.uniforms.f_roots).toHaveLength(3);
    }
  });

  it('adds the orbit-trap lines only when the coloring asks for them', () => {
    const spec = scene({}, { type: 'orbitTrap' });
    expect(spec.coloring.needs).toContain('trap');
    const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program!.raw });
    expect(program.source).toMatch(/ch\.trap = min\(ch\.trap/);
    expect(program.source).toContain('#define F_ORBIT_TRAP 1');
  });

  it('rejects bad Newton parameters with a message naming the path', () => {
    const parsed = parseDocument({ keyframes: [{ fractal: { type: 'newton', roots: [[1, 'x']] } }] });
    expect(parsed.ok).toBe(false);
    if (!parsed.ok) expect(parsed.errors.join('\n')).toContain('keyframes[0].fractal.roots[0][1]');
  });
});
