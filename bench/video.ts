/**
 * `npm run bench:video`: the same 3-second 1280×720 animation (issue 7) exported through WebCodecs and
 * through ffmpeg.wasm in one browser run. Frames are rendered first and encoded after (`separateStages`),
 * so encode time is the encoder's alone; the section in `bench/results.md` sits between `<!-- video -->`.
 */
import { join } from 'node:path';
import { ROOT, withRenderPage } from '../cli/app.ts';
import type { VideoResult } from '../src/export/renderApi.ts';
import { writeSection } from './results.ts';
import { VIDEO_DOCUMENT, VIDEO_FPS, VIDEO_SECONDS } from './videoDocument.ts';

const FPS = VIDEO_FPS;
const SECONDS = VIDEO_SECONDS;
const DOC = VIDEO_DOCUMENT;

type Ok = Extract<VideoResult, { ok: true }>;

async function main(): Promise<void> {
  const results = await withRenderPage(async (page) => {
    const out: Ok[] = [];
    for (const encoder of ['webcodecs', 'ffmpeg'] as const) {
      const result = await page.evaluate(
        ([d, e]) => window.chaosRender!.video(d, { encoder: e, separateStages: true }),
        [JSON.stringify(DOC), encoder] as const,
      );
      if (!result.ok) throw new Error(`${encoder}: ${result.error}`);
      console.log(
        `${encoder}: render ${result.renderMs.toFixed(0)} ms, encode ${result.encodeMs.toFixed(0)} ms`,
      );
      out.push(result);
    }
    return out;
  });
  const [web, ff] = results as [Ok, Ok];
  const row = (r: Ok, name: string) =>
    `| ${name} | ${r.frames} | ${r.renderMs.toFixed(0)} ms | ${r.encodeMs.toFixed(0)} ms | ` +
    `${((r.frames / r.encodeMs) * 1000).toFixed(1)} | ${(Buffer.byteLength(r.base64, 'base64') / 1024).toFixed(0)} KB |`;
  const ratio = ff.encodeMs / web.encodeMs;
  writeSection(
    join(ROOT, 'bench/results.md'),
    'video',
    `## Video export (issue 7)

Run ${new Date().toISOString()}: ${SECONDS} s at ${FPS} fps, 1280×720, H.264 MP4 at 8 Mbit/s, a zoom from the full view
into the seahorse valley (256 iterations). Frames are rendered first, then encoded, so the two times do not overlap.

| path | frames | render | encode | encoded frames/s | file |
|---|---|---|---|---|---|
${row(web, 'WebCodecs VideoEncoder + mediabunny')}
${row(ff, 'ffmpeg.wasm (libx264 veryfast, single thread)')}

WebCodecs encodes ${ratio.toFixed(1)}× faster than ffmpeg.wasm (target ≥ 4×). Encode time includes muxing and, for
ffmpeg.wasm, handing the frames to its worker; loading its 32 MB core (once per export) is not counted.`,
  );
  console.log(`encode ratio ffmpeg / webcodecs: ${ratio.toFixed(2)}`);
}

await main();
