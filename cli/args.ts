import { parseArgs } from 'node:util';
import { BACKENDS } from '../src/document/schema.ts';

export const USAGE =
  'usage: npm run render -- DOC --out FILE.png|FILE.svg [--raw FILE] [--width W --height H] [--precision P] ' +
  '[--backend B] [--keyframe K]   (DOC: a .json file or a share URL)';

export interface CliArgs {
  /** a file path or a share URL */
  readonly doc: string;
  readonly out: string;
  readonly format: 'png' | 'svg';
  readonly raw?: string;
  readonly width?: number;
  readonly height?: number;
  readonly precision?: string;
  readonly backend?: string;
  readonly keyframe?: number;
}

export type ParsedArgs =
  { ok: true; args: CliArgs } | { ok: true; help: true } | { ok: false; error: string };

function positiveInt(flag: string, text: string | undefined, min: number): number | string | undefined {
  if (text === undefined) return undefined;
  const value = Number(text);
  if (!/^\d+$/.test(text) || !Number.isInteger(value) || value < min) {
    return `${flag}: expected an integer ≥ ${min}, got ${JSON.stringify(text)}`;
  }
  return value;
}

/** Parses the command line (without `node` and the script); never throws, every problem names the flag. */
export function parseCliArgs(argv: readonly string[]): ParsedArgs {
  let parsed;
  try {
    parsed = parseArgs({
      args: [...argv],
      allowPositionals: true,
      strict: true,
      options: {
        out: { type: 'string', short: 'o' },
        raw: { type: 'string' },
        width: { type: 'string' },
        height: { type: 'string' },
        precision: { type: 'string' },
        backend: { type: 'string' },
        keyframe: { type: 'string' },
        help: { type: 'boolean', short: 'h' },
      },
    });
  } catch (error) {
    // node's messages name the flag ("Unknown option '--colour'", "Option '--out <value>' argument missing").
    return { ok: false, error: `${(error as Error).message}; ${USAGE}` };
  }
  const { values, positionals } = parsed;
  if (values.help) return { ok: true, help: true };
  if (positionals.length === 0)
    return { ok: false, error: `missing DOC (a .json file or a share URL); ${USAGE}` };
  if (positionals.length > 1) {
    return {
      ok: false,
      error: `expected one DOC, got ${positionals.length}: ${positionals.map((p) => JSON.stringify(p)).join(', ')}`,
    };
  }
  if (!values.out) return { ok: false, error: `--out: required (the .png or .svg file to write); ${USAGE}` };
  const extension = /\.(png|svg)$/i.exec(values.out)?.[1]?.toLowerCase();
  if (extension !== 'png' && extension !== 'svg') {
    return {
      ok: false,
      error: `--out: expected a file name ending in .png or .svg, got ${JSON.stringify(values.out)}`,
    };
  }
  if (values.raw !== undefined && values.raw === values.out) {
    return { ok: false, error: '--raw: must be a different file from --out' };
  }
  const width = positiveInt('--width', values.width, 1);
  const height = positiveInt('--height', values.height, 1);
  const keyframe = positiveInt('--keyframe', values.keyframe, 0);
  for (const checked of [width, height, keyframe])
    if (typeof checked === 'string') return { ok: false, error: checked };
  if (values.backend !== undefined && !(BACKENDS as readonly string[]).includes(values.backend)) {
    return {
      ok: false,
      error: `--backend: expected one of ${BACKENDS.join(', ')}, got ${JSON.stringify(values.backend)}`,
    };
  }
  if (values.precision !== undefined && values.precision === '')
    return { ok: false, error: '--precision: empty' };
  return {
    ok: true,
    args: {
      doc: positionals[0]!,
      out: values.out,
      format: extension,
      ...(values.raw !== undefined ? { raw: values.raw } : {}),
      ...(width !== undefined ? { width: width as number } : {}),
      ...(height !== undefined ? { height: height as number } : {}),
      ...(keyframe !== undefined ? { keyframe: keyframe as number } : {}),
      ...(values.precision !== undefined ? { precision: values.precision } : {}),
      ...(values.backend !== undefined ? { backend: values.backend } : {}),
    },
  };
}
