import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { keptDeltaProgram, sceneProgram } from '../../src/renderers/webgl2/sceneProgram.ts';
import type { SceneSpec } from '../../src/scene/sceneSpec.ts';
import type { AssembledProgram } from '../../src/shaders/assemble.ts';

/**
 * Rewrites an assembled WebGL2 fragment program (GLSL ES 3.00 as three.js compiles it) into the Vulkan-style
 * GLSL 4.50 that naga's GLSL front end reads: a `#version` line, a location on the output, the loose
 * uniforms gathered into one block (naga accepts uniforms only in blocks), and each combined sampler split
 * into a texture and a sampler bound outside it. Statements are otherwise left untouched, so naga
 * type-checks the code the browser compiles.
 */
export function toNagaGlsl(source: string): string {
  const uniform = /^\s*uniform\s+(\w+)\s+(\w+(?:\s*\[[^\]]+\])?)\s*;.*$/;
  const samplers: string[] = [];
  let text = source
    .split('\n')
    .filter((line) => {
      const m = /^\s*uniform\s+sampler2D\s+(\w+)\s*;/.exec(line);
      if (m) samplers.push(m[1]!);
      return !m && !/^\s*precision\s+\w+\s+sampler2D\s*;/.test(line);
    })
    .join('\n');
  for (const name of samplers)
    text = text.replaceAll(`texelFetch(${name},`, `texelFetch(sampler2D(${name}_t, ${name}_s),`);
  const textures = samplers.flatMap((name, k) => [
    `layout(set = 1, binding = ${2 * k}) uniform texture2D ${name}_t;`,
    `layout(set = 1, binding = ${2 * k + 1}) uniform sampler ${name}_s;`,
  ]);
  const lines = text.split('\n');
  // A uniform declared in both branches of an #if would repeat: keep one copy of each declaration.
  const members = [
    ...new Set(
      lines.flatMap((line) => {
        const m = uniform.exec(line);
        return m ? [`  ${m[1]} ${m[2]};`] : [];
      }),
    ),
  ];
  const rest = lines
    .filter((line) => !uniform.test(line))
    .map((line) =>
      /^\s*out\s+vec4\s+fragColor\s*;/.test(line) ? 'layout(location = 0) out vec4 fragColor;' : line,
    );
  // Array sizes may be defines (F_ROOT_COUNT), so the block follows the defines, which lead the program.
  const firstCode = rest.findIndex((line) => line.trim() !== '' && !line.startsWith('#define'));
  const block = members.length ? [`layout(set = 0, binding = 0) uniform Uniforms {`, ...members, `};`] : [];
  return ['#version 450', ...rest.slice(0, firstCode), ...block, ...textures, ...rest.slice(firstCode)].join(
    '\n',
  );
}

/** naga is a developer tool: machines without it skip the validation tests. */
const NAGA = process.env.NAGA ?? '/usr/local/bin/naga';
export const nagaAvailable = existsSync(NAGA);

/** naga's complaints about an assembled fragment program (rewritten by `toNagaGlsl`), or undefined. */
export function nagaErrors(source: string, name: string): string | undefined {
  const dir = mkdtempSync(join(tmpdir(), 'chaos-naga-'));
  const file = join(dir, `${name.replace(/[^\w]+/g, '_')}.frag`);
  try {
    writeFileSync(file, toNagaGlsl(source));
    // NO_COLOR keeps terminal escapes out of the failure message.
    execFileSync(NAGA, ['--input-kind', 'glsl', '--shader-stage', 'frag', file], {
      stdio: 'pipe',
      timeout: 20000,
      env: { ...process.env, NO_COLOR: '1' },
    });
    return undefined;
  } catch (error) {
    const e = error as { stdout?: Buffer; stderr?: Buffer };
    return `${name}:\n${e.stdout ?? ''}${e.stderr ?? ''}`;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** naga's complaints about both programs of a scene (raw and color output); empty when both validate. */
export function sceneNagaErrors(spec: SceneSpec, name: string): string[] {
  const programs: [string, AssembledProgram][] = (['raw', 'color'] as const).map((output) => [
    output,
    sceneProgram(spec, output),
  ]);
  // float32 deltas also run as the pass that keeps checkpoints for a raise of the limit
  if (spec.deep && spec.deep.deltas !== 'double') programs.push(['kept', keptDeltaProgram(spec)]);
  return programs.flatMap(([output, program]) => {
    const error = nagaErrors(program.source, `${name} ${output}`);
    return error === undefined ? [] : [error];
  });
}
