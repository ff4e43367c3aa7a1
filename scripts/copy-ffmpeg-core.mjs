// Copies ffmpeg.wasm's single-thread core (ESM build, ~32 MB) into public/ffmpeg/ so the app serves it
// itself (no CDN). Run after install and before builds; the copy is git-ignored to keep the repo lean.
import { copyFileSync, existsSync, mkdirSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const from = join(root, 'node_modules/@ffmpeg/core/dist/esm');
const to = join(root, 'public/ffmpeg');
if (!existsSync(from)) {
  console.warn('copy-ffmpeg-core: @ffmpeg/core is not installed; video export falls back to WebCodecs only');
  process.exit(0);
}
mkdirSync(to, { recursive: true });
for (const name of ['ffmpeg-core.js', 'ffmpeg-core.wasm']) {
  const source = join(from, name);
  const target = join(to, name);
  if (existsSync(target) && statSync(target).size === statSync(source).size) continue;
  copyFileSync(source, target);
}
