import { describe, expect, it } from 'vitest';
import { parseCliArgs } from '../../cli/args.ts';
import { parseVideoArgs } from '../../cli/video.ts';

function error(argv: string[]): string {
  const parsed = parseCliArgs(argv);
  if (parsed.ok) throw new Error('expected a failure');
  return parsed.error;
}

describe('command line arguments', () => {
  it('parses DOC, --out and every option', () => {
    const parsed = parseCliArgs([
      'scene.json',
      '--out',
      'out/a.png',
      '--raw',
      'out/a.raw',
      '--width',
      '800',
      '--height',
      '600',
      '--precision',
      'f32',
      '--backend',
      'webgl2',
      '--keyframe',
      '0',
    ]);
    expect(parsed).toEqual({
      ok: true,
      args: {
        doc: 'scene.json',
        out: 'out/a.png',
        format: 'png',
        raw: 'out/a.raw',
        width: 800,
        height: 600,
        precision: 'f32',
        backend: 'webgl2',
        keyframe: 0,
      },
    });
  });

  it('accepts --flag=value, a share URL and .svg output', () => {
    const parsed = parseCliArgs(['http://127.0.0.1:5173/#doc=abc', '--out=tree.SVG']);
    expect(parsed).toEqual({
      ok: true,
      args: { doc: 'http://127.0.0.1:5173/#doc=abc', out: 'tree.SVG', format: 'svg' },
    });
  });

  it('answers --help', () => {
    expect(parseCliArgs(['--help'])).toEqual({ ok: true, help: true });
  });

  it('names the missing or bad part', () => {
    expect(error([])).toMatch(/^missing DOC/);
    expect(error(['a.json'])).toMatch(/^--out: required/);
    expect(error(['a.json', 'b.json', '--out', 'x.png'])).toBe('expected one DOC, got 2: "a.json", "b.json"');
    expect(error(['a.json', '--out', 'x.jpg'])).toBe(
      '--out: expected a file name ending in .png or .svg, got "x.jpg"',
    );
    expect(error(['a.json', '--out', 'x.png', '--width', '0'])).toBe(
      '--width: expected an integer from 1 to 65536, got "0"',
    );
    expect(error(['a.json', '--out', 'x.png', '--height', '12.5'])).toBe(
      '--height: expected an integer from 1 to 65536, got "12.5"',
    );
    expect(error(['a.json', '--out', 'x.png', '--width', 'wide'])).toBe(
      '--width: expected an integer from 1 to 65536, got "wide"',
    );
    expect(error(['a.json', '--out', 'x.png', '--keyframe', '-1'])).toMatch(/--keyframe/);
    expect(error(['a.json', '--out', 'x.png', '--backend', 'metal'])).toBe(
      '--backend: expected one of auto, webgl2, webgpu, got "metal"',
    );
    expect(error(['a.json', '--out', 'x.png', '--raw', 'x.png'])).toBe(
      '--raw: must be a different file from --out',
    );
    expect(error(['a.json', '--out', 'x.png', '--colour', 'red'])).toMatch(
      /^--colour: unknown option; usage:/,
    );
    expect(error(['a.json', '--out'])).toMatch(/--out/);
  });

  it('quotes the supported range and answers in its own words', () => {
    expect(error(['a.json', '--out', 'x.png', '--width', '1e9'])).toBe(
      '--width: expected an integer from 1 to 65536, got "1e9"',
    );
    expect(error(['a.json', '--out', 'x.png', '--width', '-5'])).toBe(
      '--width: expected an integer from 1 to 65536, got "-5"',
    );
    expect(error(['a.json', '--out', 'x.png', '--height', '65537'])).toBe(
      '--height: expected an integer from 1 to 65536, got "65537"',
    );
    expect(error(['a.json', '--out'])).toMatch(/^--out: expected a value after it; usage:/);
    expect(error(['a.json', '--out', 'x.png', '--help=yes'])).toMatch(/^--help: takes no value; usage:/);
    expect(error(['a.json', '--out', 'x.png', '-q'])).toMatch(/^-q: unknown option; usage:/);
  });
});

describe('video command line arguments', () => {
  it('takes --backend as a still does, and names a bad one', () => {
    const parsed = parseVideoArgs(['a.json', '--video', 'x.mp4', '--backend', 'webgpu']);
    expect(parsed.ok && parsed.args.options).toEqual({ format: 'mp4', encoder: 'auto', backend: 'webgpu' });
    const bare = parseVideoArgs(['a.json', '--video', 'x.webm']);
    expect(bare.ok && bare.args.options).toEqual({ format: 'webm', encoder: 'auto' });
    expect(parseVideoArgs(['a.json', '--video', 'x.mp4', '--backend', 'metal'])).toEqual({
      ok: false,
      error: '--backend: expected one of auto, webgl2, webgpu, got "metal"',
    });
  });
});
