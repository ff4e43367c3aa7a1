import { z } from '../schema/zod.ts';

interface SchemaPlugin {
  readonly id: string;
  readonly schema: z.ZodType;
}

/**
 * A union over registered plugins, keyed by a discriminator field. It looks plugins up when it parses (so
 * run-time registration works), defaults a missing discriminator, and reports unknown ids by name.
 */
export function pluginUnion(
  key: string,
  kind: string,
  lookup: { get(id: string): SchemaPlugin | undefined; ids(): string[] },
  defaultId: () => string,
) {
  return z.unknown().transform((value, ctx): Record<string, unknown> & { readonly [k: string]: unknown } => {
    const input = value === undefined ? {} : value;
    if (typeof input !== 'object' || input === null || Array.isArray(input)) {
      ctx.addIssue({ code: 'custom', message: `expected an object` });
      return z.NEVER;
    }
    const record = input as Record<string, unknown>;
    const id = record[key] === undefined ? defaultId() : record[key];
    const plugin = typeof id === 'string' ? lookup.get(id) : undefined;
    if (!plugin) {
      ctx.addIssue({
        code: 'custom',
        path: [key],
        message: `unknown ${kind} ${JSON.stringify(id)}; expected one of ${lookup.ids().join(', ')}`,
      });
      return z.NEVER;
    }
    const parsed = plugin.schema.safeParse({ ...record, [key]: id });
    if (!parsed.success) {
      for (const issue of parsed.error.issues) {
        ctx.addIssue({ code: 'custom', path: issue.path, message: issueMessage(issue) });
      }
      return z.NEVER;
    }
    return parsed.data as Record<string, unknown>;
  });
}

/** One message per issue, phrased for people (unknown keys named, zod's defaults kept otherwise). */
export function issueMessage(issue: z.core.$ZodIssue): string {
  if (issue.code === 'unrecognized_keys') {
    return `unknown field${issue.keys.length > 1 ? 's' : ''} ${issue.keys.map((k) => `"${k}"`).join(', ')}`;
  }
  if (issue.code === 'invalid_value' && issue.values.length === 1) {
    return `expected ${JSON.stringify(issue.values[0])}`;
  }
  return issue.message;
}
