import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import ts from 'typescript';

/**
 * The repository's TypeScript import graph, read with the compiler's own parser so that every form counts:
 * static imports (type-only too: a cycle of types is still a cycle in the design), `export … from`, dynamic
 * `import()` and `typeof import()`. A worker's `new URL('…worker.ts', import.meta.url)` is not an import:
 * the worker is its own module graph, started at run time.
 */

export const ROOT = resolve(import.meta.dirname, '../..');

/** Top-level folders whose files make up the graph, plus the configuration files at the root. */
export const SCANNED = ['src', 'cli', 'bench', 'tests', 'e2e'] as const;

export type ImportGraph = ReadonlyMap<string, readonly string[]>;

function listTs(dir: string): string[] {
  const out: string[] = [];
  for (const entry of readdirSync(dir)) {
    const path = join(dir, entry);
    if (statSync(path).isDirectory()) out.push(...listTs(path));
    else if (path.endsWith('.ts')) out.push(path);
  }
  return out;
}

/** Module specifiers of one file's source, in source order. */
export function specifiers(fileName: string, source: string): string[] {
  const file = ts.createSourceFile(fileName, source, ts.ScriptTarget.Latest, false, ts.ScriptKind.TS);
  const out: string[] = [];
  const visit = (node: ts.Node): void => {
    if (
      (ts.isImportDeclaration(node) || ts.isExportDeclaration(node)) &&
      node.moduleSpecifier &&
      ts.isStringLiteral(node.moduleSpecifier)
    )
      out.push(node.moduleSpecifier.text);
    else if (
      ts.isCallExpression(node) &&
      node.expression.kind === ts.SyntaxKind.ImportKeyword &&
      node.arguments[0] &&
      ts.isStringLiteralLike(node.arguments[0])
    )
      out.push(node.arguments[0].text);
    else if (
      ts.isImportTypeNode(node) &&
      ts.isLiteralTypeNode(node.argument) &&
      ts.isStringLiteral(node.argument.literal)
    )
      out.push(node.argument.literal.text);
    ts.forEachChild(node, visit);
  };
  visit(file);
  return out;
}

const toPosix = (path: string): string => path.split(sep).join('/');

/** Edges between repository files (paths relative to the root, `/`-separated); packages are left out. */
export function importGraph(root = ROOT): ImportGraph {
  const files = [
    ...SCANNED.flatMap((dir) => listTs(join(root, dir))),
    ...readdirSync(root)
      .filter((name) => name.endsWith('.ts'))
      .map((name) => join(root, name)),
  ];
  const graph = new Map<string, string[]>();
  for (const file of files) {
    const targets = specifiers(file, readFileSync(file, 'utf8'))
      .filter((spec) => spec.startsWith('.'))
      .map((spec) => resolve(dirname(file), spec.replace(/\?.*$/, '')))
      .filter((target) => target.endsWith('.ts') && existsSync(target))
      .map((target) => toPosix(relative(root, target)));
    graph.set(toPosix(relative(root, file)), [...new Set(targets)]);
  }
  return graph;
}

/**
 * Every cycle's component: each strongly connected set of more than one node (or a node importing itself),
 * sorted. Breaking every cycle means splitting every component.
 */
export function components(graph: ImportGraph): string[][] {
  const index = new Map<string, number>();
  const low = new Map<string, number>();
  const stack: string[] = [];
  const onStack = new Set<string>();
  const found: string[][] = [];
  let next = 0;
  const connect = (node: string): void => {
    index.set(node, next);
    low.set(node, next);
    next++;
    stack.push(node);
    onStack.add(node);
    for (const target of graph.get(node) ?? []) {
      if (!index.has(target)) {
        connect(target);
        low.set(node, Math.min(low.get(node)!, low.get(target)!));
      } else if (onStack.has(target)) low.set(node, Math.min(low.get(node)!, index.get(target)!));
    }
    if (low.get(node) === index.get(node)) {
      const component: string[] = [];
      let member: string;
      do {
        member = stack.pop()!;
        onStack.delete(member);
        component.push(member);
      } while (member !== node);
      if (component.length > 1 || (graph.get(node) ?? []).includes(node)) found.push(component);
    }
  };
  for (const node of [...graph.keys()].sort()) if (!index.has(node)) connect(node);
  return found.map((component) => component.sort());
}

/** One cycle through each component, `a → b → … → a`, so a failure names the files to untangle. */
export function cycles(graph: ImportGraph): string[][] {
  return components(graph).map((component) => cycleThrough(graph, new Set(component)));
}

/** A shortest cycle from the component's first node (in sorted order) back to itself, inside the component. */
export function cycleThrough(graph: ImportGraph, members: Iterable<string>): string[] {
  const component = new Set(members);
  const start = [...component].sort()[0]!;
  const previous = new Map<string, string>();
  const queue = [start];
  for (let i = 0; i < queue.length; i++) {
    const node = queue[i]!;
    for (const target of [...(graph.get(node) ?? [])].sort()) {
      if (!component.has(target)) continue;
      if (target === start) {
        const path = [node];
        while (path[0] !== start) path.unshift(previous.get(path[0]!)!);
        return [...path, start];
      }
      if (!previous.has(target)) {
        previous.set(target, node);
        queue.push(target);
      }
    }
  }
  return [start, start];
}

/** The folder a file belongs to at `depth` path segments (`src/document/x.ts` → `src/document` at 2). */
export function folderOf(file: string, depth: number): string {
  const parts = file.split('/');
  return parts.length > depth ? parts.slice(0, depth).join('/') : parts.slice(0, -1).join('/') || '.';
}

/** The graph between folders, keeping for each folder edge the file imports that make it. */
export function folderGraph(
  graph: ImportGraph,
  folderFor: (file: string) => string | undefined,
): { graph: ImportGraph; because: ReadonlyMap<string, readonly string[]> } {
  const edges = new Map<string, Set<string>>();
  const because = new Map<string, string[]>();
  for (const [file, targets] of graph) {
    const from = folderFor(file);
    if (from === undefined) continue;
    if (!edges.has(from)) edges.set(from, new Set());
    for (const target of targets) {
      const to = folderFor(target);
      if (to === undefined || to === from) continue;
      edges.get(from)!.add(to);
      const key = `${from} → ${to}`;
      because.set(key, [...(because.get(key) ?? []), `${file} → ${target}`]);
    }
  }
  return { graph: new Map([...edges].map(([k, v]) => [k, [...v]])), because };
}

/** A cycle written out for a failure message. */
export function describeCycle(cycle: readonly string[]): string {
  return cycle.join(' → ');
}
