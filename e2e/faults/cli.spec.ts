import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test } from '@playwright/test';
import fc from 'fast-check';
import { recordFaultCounts } from '../../tests/support/faultCounts.ts';
import { INJECTED, SEED } from '../../tests/support/faultInputs.ts';

/**
 * The command line as a process: a bad argument list gets one JSON line with `ok: false` naming the
 * argument, before any build or browser (the build folder it would use is never made).
 */
const run = promisify(execFile);
const ROOT = resolve(import.meta.dirname, '../..');
const dir = mkdtempSync(join(tmpdir(), 'chaos-cli-faults-'));
const doc = join(dir, 'scene.json');
writeFileSync(doc, '{}');

test('bad command lines answer with one JSON line naming the argument, without building', async () => {
  test.setTimeout(180_000);
  const flags = ['--width', '--height', '--keyframe', '--backend', '--out', '--raw', '--precision'];
  const values = ['-5', '1e9', '65537', '0.5', '', 'wide', ...INJECTED];
  const sampled = fc
    .sample(fc.tuple(fc.constantFrom(...flags), fc.constantFrom(...values)), { seed: SEED, numRuns: 1 })
    .map(([flag, value]) => ({
      argv: [doc, ...(flag === '--out' ? [] : ['--out', join(dir, 'x.png')]), flag, value],
      names: flag,
    }));
  const cases = [
    { argv: [doc, '--out', '/proc/nope/x.png'], names: '--out' },
    { argv: [doc, '--video', '/proc/nope/x.mp4'], names: '--video' },
    { argv: [doc, '--out', join(dir, 'x.png'), '--width', '-5'], names: '--width' },
    { argv: [doc, '--out', join(dir, 'x.png'), '--colour', 'red'], names: '--colour' },
    { argv: [join(dir, 'missing.json'), '--out', join(dir, 'x.png')], names: 'DOC' },
    ...sampled,
  ];
  // a build folder that does not exist: a CLI that got as far as building would make it
  const outDir = join(dir, 'never-built');
  const answers = await Promise.all(
    cases.map(({ argv }) =>
      run('npx', ['tsx', 'cli/render.ts', ...argv], {
        cwd: ROOT,
        env: { ...process.env, CHAOS_OUT_DIR: outDir },
        timeout: 120_000,
      }).then(
        (r) => ({ code: 0, stdout: r.stdout }),
        (error: { code: number; stdout: string }) => ({ code: error.code, stdout: error.stdout }),
      ),
    ),
  );
  let passed = 0;
  cases.forEach(({ names }, i) => {
    const { code, stdout } = answers[i]!;
    const lines = stdout.trim().split('\n');
    expect(lines).toHaveLength(1);
    const json = JSON.parse(lines[0]!) as { ok: boolean; error: string };
    expect(code).toBe(1);
    expect(json.ok).toBe(false);
    expect(json.error.startsWith(`${names}: `)).toBe(true);
    passed++;
  });
  expect(existsSync(outDir)).toBe(false);
  recordFaultCounts('cli-processes', {
    door: 'command line',
    cases: 'processes',
    tried: cases.length,
    passed,
    seed: SEED,
  });
});
