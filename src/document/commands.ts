import type { ChaosDocument, Keyframe, Settings } from './schema.ts';
import { keyframeSchema, documentSchema } from './schema.ts';
import { formatIssues, DocumentError } from './errors.ts';
import { MAX_KEYFRAMES } from '../schema/limits.ts';

/** A command is a named, pure change of the document (the paper's command pattern). */
export interface Command {
  readonly label: string;
  apply(doc: ChaosDocument): ChaosDocument;
}

function checkIndex(doc: ChaosDocument, index: number): void {
  if (!Number.isInteger(index) || index < 0 || index >= doc.keyframes.length) {
    throw new DocumentError([`keyframes[${index}]: no such keyframe`]);
  }
}

/** The keyframe limit holds for edits as for documents opened: a longer one could not be opened again. */
function checkRoom(doc: ChaosDocument): void {
  if (doc.keyframes.length >= MAX_KEYFRAMES)
    throw new DocumentError([`keyframes: a document holds at most ${MAX_KEYFRAMES} keyframes`]);
}

/** Validates a keyframe edit with the schema; the message names the field relative to the document. */
function validKeyframe(candidate: unknown, index: number): Keyframe {
  const parsed = keyframeSchema.safeParse(candidate);
  if (!parsed.success)
    throw new DocumentError(formatIssues(parsed.error).map((m) => `keyframes[${index}].${m}`));
  return parsed.data;
}

function replaceKeyframe(doc: ChaosDocument, index: number, keyframe: Keyframe): ChaosDocument {
  const keyframes = doc.keyframes.slice();
  keyframes[index] = keyframe;
  return { ...doc, keyframes };
}

/** Sets `keyframes[index].part.field = value` (part: fractal, render or shader). */
export function setParam(
  index: number,
  part: 'fractal' | 'render' | 'shader',
  field: string,
  value: unknown,
): Command {
  return {
    label: `set ${part}.${field}`,
    apply(doc) {
      checkIndex(doc, index);
      const keyframe = doc.keyframes[index]!;
      if (keyframe[part][field] === value) return doc;
      const next = { ...keyframe, [part]: { ...keyframe[part], [field]: value } };
      return replaceKeyframe(doc, index, validKeyframe(next, index));
    },
  };
}

/** Replaces a whole part: switching the fractal type, say. Missing fields take their defaults. */
export function setPart(
  index: number,
  part: 'fractal' | 'render' | 'shader',
  params: Record<string, unknown>,
): Command {
  return {
    label: `set ${part}`,
    apply(doc) {
      checkIndex(doc, index);
      const keyframe = doc.keyframes[index]!;
      const next: Record<string, unknown> = { ...keyframe, [part]: params };
      // A new fractal may not fit the old method or coloring: fall back to the fractal's own defaults then.
      const parsed = keyframeSchema.safeParse(next);
      if (!parsed.success && part === 'fractal')
        return replaceKeyframe(doc, index, validKeyframe({ fractal: params }, index));
      return replaceKeyframe(doc, index, validKeyframe(next, index));
    },
  };
}

/** Moves the 2D view (center as decimal strings, scale, rotation) of a keyframe. */
export function setView(
  index: number,
  view: { center?: readonly [string, string]; scale?: string; rotation?: number },
): Command {
  return {
    label: 'move view',
    apply(doc) {
      checkIndex(doc, index);
      const keyframe = doc.keyframes[index]!;
      const render = { ...keyframe.render, ...view };
      return replaceKeyframe(doc, index, validKeyframe({ ...keyframe, render }, index));
    },
  };
}

export function setSettings(patch: Partial<Settings>): Command {
  return {
    label: 'change settings',
    apply(doc) {
      const parsed = documentSchema.safeParse({ ...doc, settings: { ...doc.settings, ...patch } });
      if (!parsed.success) throw new DocumentError(formatIssues(parsed.error));
      return parsed.data;
    },
  };
}

export function addKeyframe(at: number, keyframe: unknown): Command {
  return {
    label: 'add keyframe',
    apply(doc) {
      checkRoom(doc);
      const keyframes = doc.keyframes.slice();
      const index = Math.max(0, Math.min(at, keyframes.length));
      keyframes.splice(index, 0, validKeyframe(keyframe, index));
      return { ...doc, keyframes };
    },
  };
}

export function duplicateKeyframe(index: number): Command {
  return {
    label: 'duplicate keyframe',
    apply(doc) {
      checkIndex(doc, index);
      checkRoom(doc);
      const keyframes = doc.keyframes.slice();
      keyframes.splice(index + 1, 0, structuredClone(doc.keyframes[index]!));
      return { ...doc, keyframes };
    },
  };
}

export function deleteKeyframe(index: number): Command {
  return {
    label: 'delete keyframe',
    apply(doc) {
      checkIndex(doc, index);
      if (doc.keyframes.length === 1)
        throw new DocumentError(['keyframes: a document keeps at least one keyframe']);
      return { ...doc, keyframes: doc.keyframes.filter((_, i) => i !== index) };
    },
  };
}

export function moveKeyframe(from: number, to: number): Command {
  return {
    label: 'move keyframe',
    apply(doc) {
      checkIndex(doc, from);
      checkIndex(doc, to);
      if (from === to) return doc;
      const keyframes = doc.keyframes.slice();
      const [moved] = keyframes.splice(from, 1);
      keyframes.splice(to, 0, moved!);
      return { ...doc, keyframes };
    },
  };
}

/** Replaces the whole document with a validated one (as an undoable edit; loading uses `store.load`). */
export function replaceDocument(next: ChaosDocument): Command {
  return { label: 'replace document', apply: () => next };
}
