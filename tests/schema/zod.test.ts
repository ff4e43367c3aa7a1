import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { z } from '../../src/schema/zod.ts';

describe('zod as the schemas use it', () => {
  it('generates no code: the setting is on before the first schema is built', async () => {
    expect(z.config().jitless).toBe(true);
    // a schema module reads the setting when it builds its schemas: parsing works without eval
    const original = globalThis.Function;
    const made: string[] = [];
    globalThis.Function = new Proxy(original, {
      construct(target, args: string[]) {
        made.push(args.join(','));
        return Reflect.construct(target, args);
      },
    });
    try {
      expect(parseDocument({ keyframes: [{ fractal: { type: 'julia' } }] }).ok).toBe(true);
    } finally {
      globalThis.Function = original;
    }
    expect(made).toEqual([]);
  });
});
