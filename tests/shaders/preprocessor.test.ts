import { describe, expect, it } from 'vitest';
import { colorings } from '../../src/registry/registry.ts';
import { DEFINE_VARIANTS, gpuCombinations, programOf } from './scenePrograms.ts';

/**
 * Two preprocessor slips that compile in one place and not another. GLSL ES rejects `#if NAME` when NAME is
 * not defined ("unexpected token after conditional expression" in ANGLE), while C preprocessors, and naga,
 * read it as 0. And the assembler writes a boolean define as 1 or 0, so `#ifdef NAME` is true for `false`
 * too: a flag must be tested with `#if NAME`.
 */
export function conditionalProblems(source: string): string[] {
  const values = new Map(
    [...source.matchAll(/^\s*#define\s+(\w+)[ \t]*(.*)$/gm)].map((m) => [m[1]!, m[2]!.trim()]),
  );
  const problems: string[] = [];
  const zeroTested = (name: string, line: string) => {
    if (values.get(name) === '0') problems.push(`${line} (${name} is 0, i.e. false, and still defined)`);
  };
  for (const m of source.matchAll(/^\s*#ifn?def\s+(\w+)/gm)) zeroTested(m[1]!, m[0].trim());
  for (const m of source.matchAll(/^\s*#(?:el)?if\s+(.*)$/gm)) {
    const line = m[0].trim();
    const expression = m[1]!.replace(/\/\/.*$/, '');
    for (const d of expression.matchAll(/defined\s*\(?\s*(\w+)\s*\)?/g)) zeroTested(d[1]!, line);
    for (const name of expression.replace(/defined\s*\(?\s*\w+\s*\)?/g, '').match(/[A-Za-z_]\w*/g) ?? []) {
      if (!values.has(name)) problems.push(`${line} (${name} is not defined)`);
    }
  }
  return problems;
}

describe('preprocessor conditionals', () => {
  it('the check tells a flag tested right from one tested wrong', () => {
    expect(
      conditionalProblems('#define A 1\n#if A\n#endif\n#ifdef B\n#endif\n#if defined(B) || A\n#endif'),
    ).toEqual([]);
    expect(conditionalProblems('#if B\n#endif\n#elif C > 1')).toEqual([
      '#if B (B is not defined)',
      '#elif C > 1 (C is not defined)',
    ]);
    expect(conditionalProblems('#define F 0\n#ifndef F\n#endif\n#if defined(F)\n#endif')).toEqual([
      '#ifndef F (F is 0, i.e. false, and still defined)',
      '#if defined(F) (F is 0, i.e. false, and still defined)',
    ]);
  });

  it('every conditional of every program tests its flags the way the assembler writes them', () => {
    // Each distinct problem once, with the first scene that shows it.
    const problems = new Map<string, string>();
    const keyframes = [
      ...gpuCombinations(),
      ...DEFINE_VARIANTS.flatMap((variant) =>
        colorings
          .all()
          .filter((c) => c.appliesTo.includes('escape'))
          .map((c) => ({
            name: `${JSON.stringify(variant)} × ${c.id}`,
            keyframe: { ...variant, shader: { type: c.id } },
          })),
      ),
    ];
    for (const { name, keyframe } of keyframes) {
      for (const output of ['color', 'raw'] as const) {
        for (const problem of conditionalProblems(programOf(keyframe, output).source)) {
          if (!problems.has(problem)) problems.set(problem, `${problem} in ${name} (${output})`);
        }
      }
    }
    expect([...problems.values()]).toEqual([]);
  });
});
