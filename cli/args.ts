import { parseArgs } from 'node:util';
import { MAX_IMAGE_SIDE, MAX_KEYFRAMES } from '../src/schema/limits.ts';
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

function wholeNumber(
  flag: string,
  text: string | undefined,
  min: number,
  max: number,
): number | string | undefined {
  if (text === undefined) return undefined;
  const value = Number(text);
  if (!/^\d+$/.test(text) || !Number.isInteger(value) || value < min || value > max) {
    return `${flag}: expected an integer from ${min} to ${max}, got ${JSON.stringify(text)}`;
  }
  return value;
}

type ParseArgsOptions = NonNullable<Parameters<typeof parseArgs>[0]>['options'];

/**
 * `--width -5` as `--width=-5`: node's parser takes a value starting with a dash for a forgotten one and
 * answers in its own words, where the flag's own check says what is wrong with the value.
 */
export function attachDashValues(argv: readonly string[], options: ParseArgsOptions): string[] {
  const out: string[] = [];
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i]!;
    const next = argv[i + 1];
    const name = arg.startsWith('--') ? arg.slice(2) : undefined;
    if (
      name !== undefined &&
      options?.[name]?.type === 'string' &&
      next !== undefined &&
      /^-[^-]/.test(next)
    ) {
      out.push(`${arg}=${next}`);
      i++;
    } else out.push(arg);
  }
  return out;
}

/** node's parser errors in this command line's words: the flag first, then what is wrong with it. */
export function describeArgsError(error: unknown, usage: string): string {
  const text = error instanceof Error ? error.message : '';
  const flag = /'(?:-\w, )?(-{1,2}[^'\s<]*)/.exec(text)?.[1];
  const code = (error as { code?: unknown }).code;
  if (flag && code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION') return `${flag}: unknown option; ${usage}`;
  if (flag && /does not take an argument/.test(text)) return `${flag}: takes no value; ${usage}`;
  if (flag && code === 'ERR_PARSE_ARGS_INVALID_OPTION_VALUE')
    return `${flag}: expected a value after it; ${usage}`;
  return `could not read the arguments; ${usage}`;
}

const OPTIONS = {
  out: { type: 'string', short: 'o' },
  raw: { type: 'string' },
  width: { type: 'string' },
  height: { type: 'string' },
  precision: { type: 'string' },
  backend: { type: 'string' },
  keyframe: { type: 'string' },
  help: { type: 'boolean', short: 'h' },
} as const;

/** Parses the command line (without `node` and the script); never throws, every problem names the flag. */
export function parseCliArgs(argv: readonly string[]): ParsedArgs {
  let parsed;
  try {
    parsed = parseArgs({
      args: attachDashValues(argv, OPTIONS),
      allowPositionals: true,
      strict: true,
      options: OPTIONS,
    });
  } catch (error) {
    return { ok: false, error: describeArgsError(error, USAGE) };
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
  const width = wholeNumber('--width', values.width, 1, MAX_IMAGE_SIDE);
  const height = wholeNumber('--height', values.height, 1, MAX_IMAGE_SIDE);
  const keyframe = wholeNumber('--keyframe', values.keyframe, 0, MAX_KEYFRAMES - 1);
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
