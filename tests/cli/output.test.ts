import { mkdtempSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { prepareOutput } from '../../cli/output.ts';

const dir = mkdtempSync(join(tmpdir(), 'chaos-out-'));

describe('output paths', () => {
  it('fails at once, naming the flag, where a folder cannot be made', async () => {
    // node's recursive mkdir never settles on this path; the test's timeout is the proof it does now
    expect(await prepareOutput('--out', '/proc/nope/x.png')).toBe(
      '--out: cannot make the folder of "/proc/nope/x.png": no such folder, and it cannot be made there',
    );
    writeFileSync(join(dir, 'file'), 'x');
    expect(await prepareOutput('--raw', join(dir, 'file', 'x.raw'))).toMatch(
      /^--raw: cannot write .*: a part of the path is a file, not a folder$/,
    );
    expect(await prepareOutput('--out', dir)).toBe(`--out: ${JSON.stringify(dir)} is a folder`);
  }, 10_000);

  it('makes missing folders and leaves no file behind', async () => {
    const out = join(dir, 'a', 'b', 'c.png');
    expect(await prepareOutput('--out', out)).toBeUndefined();
    expect(readdirSync(join(dir, 'a', 'b'))).toEqual([]);
  });
});
