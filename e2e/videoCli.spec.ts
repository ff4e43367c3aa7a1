import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test } from '@playwright/test';
import { demux } from './videoClient.ts';

/** `npm run render -- DOC --video OUT.mp4`: the whole animation from the command line, one JSON line out. */

const run = promisify(execFile);
const ROOT = resolve(import.meta.dirname, '..');

test('npm run render -- DOC --video OUT.mp4 prints frames and ms and writes a readable MP4', async () => {
  test.setTimeout(180_000);
  const dir = mkdtempSync(join(tmpdir(), 'chaos-video-cli-'));
  const doc = join(dir, 'zoom.json');
  writeFileSync(
    doc,
    JSON.stringify({
      settings: { width: 96, height: 64, fps: 8, framesPerKeyframe: 4 },
      keyframes: [
        { fractal: { type: 'mandelbrot', iterations: 100 } },
        { fractal: { type: 'mandelbrot', iterations: 100 }, render: { scale: '0.5' } },
      ],
    }),
  );
  const out = join(dir, 'clips', 'zoom.mp4');
  // `npm run render --` is `tsx cli/render.ts`; CHAOS_OUT_DIR passes through, so it uses this run's build.
  const { stdout } = await run('npm', ['run', '--silent', 'render', '--', doc, '--video', out], {
    cwd: ROOT,
    env: process.env,
  });
  const lines = stdout.trim().split('\n');
  expect(lines).toHaveLength(1);
  const json = JSON.parse(lines[0]!) as Record<string, unknown>;
  expect(json).toMatchObject({
    ok: true,
    out,
    format: 'mp4',
    frames: 5,
    fps: 8,
    width: 96,
    height: 64,
  });
  expect(typeof json.ms).toBe('number');
  expect(json.ms as number).toBeGreaterThan(0);

  const clip = await demux(new Uint8Array(readFileSync(out)));
  expect(clip.packets.length).toBe(5);
  expect(clip.duration).toBeCloseTo(5 / 8, 3);
  expect([clip.width, clip.height]).toEqual([96, 64]);
  expect(clip.config.codec).toMatch(/^avc1\./);
});
