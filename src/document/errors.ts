import type { z } from '../schema/zod.ts';
import { issueMessage } from './pluginUnion.ts';

/** `keyframes[0].fractal.iterations` from zod's path array. */
export function formatPath(path: readonly PropertyKey[]): string {
  let out = '';
  for (const part of path) {
    if (typeof part === 'number') out += `[${part}]`;
    else out += (out ? '.' : '') + String(part);
  }
  return out;
}

export function formatIssues(error: z.ZodError): string[] {
  return error.issues.map((issue) => {
    const path = formatPath(issue.path);
    return path ? `${path}: ${issueMessage(issue)}` : issueMessage(issue);
  });
}

/** A rejected document: every problem, each naming the field. */
export class DocumentError extends Error {
  constructor(readonly problems: readonly string[]) {
    super(problems.join('; '));
    this.name = 'DocumentError';
  }
}
