import { parseDocumentJson, serializeDocument } from '../document/document.ts';
import type { DocumentStore } from '../document/store.ts';
import type { Messages } from './messages.ts';

/** Documents on disk: `.chaos.json`, the same JSON the store holds (defaults included, so files are explicit). */
export const FILE_SUFFIX = '.chaos.json';
const MAX_FILE_BYTES = 16 << 20;

export function saveDocumentFile(store: DocumentStore, name = 'fractal'): void {
  const blob = new Blob([serializeDocument(store.document)], { type: 'application/json' });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name.endsWith(FILE_SUFFIX) ? name : name + FILE_SUFFIX;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Reads, validates and opens a file; a bad file leaves the open document as it was. Resolves true if opened. */
export async function openDocumentFile(
  file: File,
  store: DocumentStore,
  messages: Messages,
): Promise<boolean> {
  const problem = (lines: string[]) => {
    messages.show('error', `"${file.name}" could not be opened; your document is unchanged.`, lines);
    return false;
  };
  if (file.size > MAX_FILE_BYTES)
    return problem([
      `the file is ${(file.size / 2 ** 20).toFixed(1)} MiB; a document is at most ${MAX_FILE_BYTES >> 20} MiB`,
    ]);
  let text: string;
  try {
    text = await file.text();
  } catch {
    return problem(['the file could not be read (moved, deleted or not permitted since it was chosen)']);
  }
  const parsed = parseDocumentJson(text);
  if (!parsed.ok) return problem(parsed.errors);
  store.load(parsed.doc, 'file');
  if (parsed.migratedFrom !== undefined) {
    messages.show('info', `Opened "${file.name}" (updated from version ${parsed.migratedFrom}).`);
  }
  return true;
}

/** A hidden file input behind the Open button and Ctrl/Cmd+O. */
export function filePicker(
  store: DocumentStore,
  messages: Messages,
): { element: HTMLInputElement; open(): void } {
  const input = document.createElement('input');
  input.type = 'file';
  input.accept = '.json,application/json';
  input.hidden = true;
  input.dataset.role = 'open-file';
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    input.value = '';
    if (file) void openDocumentFile(file, store, messages);
  });
  return { element: input, open: () => input.click() };
}

/** Dropping a file anywhere on the page opens it. */
export function acceptDroppedFiles(target: HTMLElement, store: DocumentStore, messages: Messages): void {
  const hasFiles = (event: DragEvent) => [...(event.dataTransfer?.types ?? [])].includes('Files');
  target.addEventListener('dragover', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault();
    event.dataTransfer!.dropEffect = 'copy';
    target.classList.add('dropping');
  });
  target.addEventListener('dragleave', (event) => {
    if (event.target === target || !target.contains(event.relatedTarget as Node | null))
      target.classList.remove('dropping');
  });
  target.addEventListener('drop', (event) => {
    target.classList.remove('dropping');
    const file = event.dataTransfer?.files[0];
    if (!file) return;
    event.preventDefault();
    void openDocumentFile(file, store, messages);
  });
}
