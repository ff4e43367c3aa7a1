import { existsSync, readFileSync, writeFileSync } from 'node:fs';

/** Replaces (or appends) one benchmark's section of `bench/results.md`, between `<!-- name -->` markers. */
export function writeSection(file: string, name: string, markdown: string): void {
  const open = `<!-- ${name} -->`;
  const close = `<!-- /${name} -->`;
  const block = `${open}\n${markdown.trim()}\n${close}`;
  const current = existsSync(file)
    ? readFileSync(file, 'utf8')
    : '# Benchmarks\n\nMeasured on the development machine (2 cores, no GPU: Chromium renders with SwiftShader). Timings are noisy; compare ratios within one run.\n';
  const start = current.indexOf(open);
  const end = current.indexOf(close);
  const next =
    start >= 0 && end > start
      ? current.slice(0, start) + block + current.slice(end + close.length)
      : `${current.trimEnd()}\n\n${block}\n`;
  writeFileSync(file, next);
}
