import { describe, expect, it } from 'vitest';
import {
  components,
  cycles,
  cycleThrough,
  describeCycle,
  folderGraph,
  importGraph,
  specifiers,
  type ImportGraph,
} from './importGraph.ts';

const graph = importGraph();

/** A src/ file's top-level folder (`src/document`); files directly in src/ belong to none. */
function srcFolder(file: string): string | undefined {
  const parts = file.split('/');
  return parts[0] === 'src' && parts.length > 2 ? parts.slice(0, 2).join('/') : undefined;
}

/** The first few file imports behind a folder import, and how many more. */
function examples(imports: readonly string[]): string {
  const shown = imports.slice(0, 3).join(', ');
  return imports.length > 3 ? `${shown} (+${imports.length - 3} more)` : shown;
}

/** Every import of `from`'s files that `allowed` refuses, as `file → target` lines. */
function violations(
  graph: ImportGraph,
  from: (file: string) => boolean,
  allowed: (target: string) => boolean,
): string[] {
  return [...graph]
    .filter(([file]) => from(file))
    .flatMap(([file, targets]) => targets.filter((t) => !allowed(t)).map((t) => `${file} → ${t}`));
}

describe('the import graph reader', () => {
  it('finds static, type-only, re-exported, dynamic and typeof imports, not worker URLs', () => {
    const source = [
      "import { a } from './a.ts';",
      "import type { B } from '../b.ts';",
      "export { c } from './c.ts';",
      "export * from './d.ts';",
      "const e = await import('./e.ts');",
      "type F = typeof import('./f.ts');",
      "new Worker(new URL('./g.worker.ts', import.meta.url));",
      "import 'side-effect';",
    ].join('\n');
    expect(specifiers('x.ts', source)).toEqual([
      './a.ts',
      '../b.ts',
      './c.ts',
      './d.ts',
      './e.ts',
      './f.ts',
      'side-effect',
    ]);
  });

  it('reports a cycle as its path, and only real cycles', () => {
    const g = new Map([
      ['a', ['b']],
      ['b', ['c']],
      ['c', ['a', 'd']],
      ['d', []],
      ['e', ['e']],
    ]);
    expect(cycles(g).map(describeCycle).sort()).toEqual(['a → b → c → a', 'e → e']);
    expect(cycles(new Map([['a', ['b']]]))).toEqual([]);
  });

  it('reads the repository: the app, its tests and tools, with resolved relative imports', () => {
    expect(graph.get('src/main.ts')).toBeDefined();
    expect(graph.get('src/document/schema.ts')).toContain('src/document/animation/easing.ts');
    expect(graph.get('tests/architecture/imports.test.ts')).toContain('tests/architecture/importGraph.ts');
  });
});

describe('architecture', () => {
  it('has no import cycle between files of src/, cli/, bench/, tests/ and e2e/', () => {
    expect(cycles(graph).map(describeCycle)).toEqual([]);
  });

  it("has no cycle between src/'s top-level folders", () => {
    const folders = folderGraph(graph, srcFolder);
    // Each tangle with every folder import inside it and the files that make it, so the failure says what to move.
    const found = components(folders.graph).map((members) => {
      const inside = new Set(members);
      const edges = members.flatMap((from) =>
        (folders.graph.get(from) ?? [])
          .filter((to) => inside.has(to))
          .map((to) => `  ${from} → ${to}: ${examples(folders.because.get(`${from} → ${to}`)!)}`),
      );
      return [`cycle ${describeCycle(cycleThrough(folders.graph, members))}`, ...edges].join('\n');
    });
    expect(found).toEqual([]);
  });

  it('src/core imports nothing outside src/core', () => {
    const inCore = (file: string) => file.startsWith('src/core/');
    expect(violations(graph, inCore, inCore)).toEqual([]);
    expect([...graph.keys()].filter(inCore).length).toBeGreaterThan(0);
  });

  it('tests/, e2e/ and bench/ share code only through tests/support', () => {
    const kits = ['tests/', 'e2e/', 'bench/'];
    const kitOf = (file: string) => kits.find((k) => file.startsWith(k));
    const found = kits.flatMap((kit) =>
      violations(
        graph,
        (file) => file.startsWith(kit),
        (target) => {
          const other = kitOf(target);
          return other === undefined || other === kit || target.startsWith('tests/support/');
        },
      ),
    );
    expect(found).toEqual([]);
  });

  it('tests/support serves the others and imports none of them', () => {
    const found = violations(
      graph,
      (file) => file.startsWith('tests/support/'),
      (target) =>
        target.startsWith('tests/support/') ||
        !['tests/', 'e2e/', 'bench/'].some((k) => target.startsWith(k)),
    );
    expect(found).toEqual([]);
  });
});
