import type { ShaderPart } from '../plugins/types.ts';
import type { ChunkLibrary, ShaderLanguage } from './library.ts';

/**
 * Builds one program from the chunks a scene names, and nothing else (three.js's `#include` resolver, the
 * paper's concatenated program fragments). Pure: the same parts give the same source, which is the cache key.
 *
 * - `#include <name>` inside a chunk pulls another chunk in, once per program.
 * - `#slot name` is replaced by the chunks the parts contribute to that slot, or by nothing.
 * - defines become `#define` lines (GLSL, booleans as 1/0) or `const` declarations (WGSL).
 * WGSL has no preprocessor, so for WGSL the assembler is one: `#if`/`#elif`/`#else`/`#endif` over the parts'
 * defines are decided here (a branch left out pulls in none of its includes or slots), and each
 * `#uniform name: type;` line becomes a member of one generated `Uniforms` struct, bound at group 0
 * binding 0 as `u` (chunks read `u.name`).
 * A missing chunk fails loudly, naming the chunk and who asked for it.
 */
export interface AssembleInput {
  readonly language: ShaderLanguage;
  readonly parts: readonly ShaderPart[];
}

export interface AssembledProgram {
  readonly language: ShaderLanguage;
  readonly source: string;
  /** Chunk names in inclusion order, for tests and diagnostics. */
  readonly chunks: readonly string[];
  readonly uniforms: Readonly<Record<string, ShaderPart['uniforms'][string]>>;
  /** WGSL: the members of the generated uniform struct, in declaration order. */
  readonly uniformDecls?: readonly UniformDecl[];
}

/** One `#uniform name: type;` line of a WGSL chunk. */
export interface UniformDecl {
  readonly name: string;
  readonly type: string;
}

export class ShaderAssemblyError extends Error {
  override name = 'ShaderAssemblyError';
}

export function assemble(library: ChunkLibrary, input: AssembleInput): AssembledProgram {
  const included = new Set<string>();
  const order: string[] = [];
  const slots = new Map<string, string[]>();
  const defines = new Map<string, string | number | boolean>();
  const uniforms: Record<string, ShaderPart['uniforms'][string]> = {};
  const generated = new Map<string, string>();

  for (const part of input.parts) {
    for (const [name, texts] of Object.entries(part.generatedChunks ?? {})) {
      const text = texts[input.language];
      if (generated.has(name) && generated.get(name) !== text)
        throw new ShaderAssemblyError(`generated chunk ${name} given two texts`);
      generated.set(name, text);
    }
    for (const [name, chunks] of Object.entries(part.slots ?? {})) {
      const list = slots.get(name) ?? [];
      for (const chunk of chunks) if (!list.includes(chunk)) list.push(chunk);
      slots.set(name, list);
    }
    for (const [name, value] of Object.entries(part.defines ?? {})) {
      const prior = defines.get(name);
      if (prior !== undefined && prior !== value)
        throw new ShaderAssemblyError(`define ${name} set twice (${prior}, ${value})`);
      defines.set(name, value);
    }
    for (const [name, value] of Object.entries(part.uniforms)) {
      if (name in uniforms) throw new ShaderAssemblyError(`uniform ${name} set by two parts`);
      uniforms[name] = value;
    }
  }

  const wgsl = input.language === 'wgsl';
  const decls = new Map<string, string>();
  const chunkText = (name: string, by: string): string => {
    const text = generated.get(name) ?? library[name];
    if (text === undefined)
      throw new ShaderAssemblyError(`missing ${input.language} chunk "${name}" (needed by ${by})`);
    return text;
  };

  // Chunks being expanded, outermost first: an include of one of them is a cycle, which include-once alone
  // would hide by emitting a chunk before the one it needs.
  const expanding: string[] = [];
  const expand = (name: string, by: string, depth: number): string => {
    if (depth > 32) throw new ShaderAssemblyError(`chunk include cycle at "${name}"`);
    const lines = chunkText(name, by).split('\n');
    const out: string[] = [];
    const branches = new Branches(defines, name);
    expanding.push(name);
    for (const line of lines) {
      if (wgsl && branches.directive(line)) continue;
      if (!branches.active) continue;
      if (wgsl) {
        const decl = /^\s*#uniform\s+(\w+)\s*:\s*(.+?)\s*;\s*(\/\/.*)?$/.exec(line);
        if (decl) {
          const type = substituteDefines(decl[2]!, defines);
          const prior = decls.get(decl[1]!);
          if (prior !== undefined && prior !== type)
            throw new ShaderAssemblyError(
              `uniform ${decl[1]} declared as ${prior} and as ${type} (in ${name})`,
            );
          decls.set(decl[1]!, type);
          continue;
        }
      }
      const include = /^\s*#include\s+<([\w/.-]+)>\s*$/.exec(line);
      if (include) {
        const dep = include[1]!;
        if (expanding.includes(dep)) {
          const path = [...expanding.slice(expanding.indexOf(dep)), dep];
          throw new ShaderAssemblyError(`chunk include cycle: ${path.join(' → ')}`);
        }
        if (!included.has(dep)) {
          included.add(dep);
          out.push(expand(dep, name, depth + 1));
          order.push(dep);
        }
        continue;
      }
      const slot = /^\s*#slot\s+([\w-]+)\s*$/.exec(line);
      if (slot) {
        for (const chunk of slots.get(slot[1]!) ?? [])
          out.push(expand(chunk, `slot ${slot[1]} of ${name}`, depth + 1).replace(/\n$/, ''));
        continue;
      }
      out.push(line);
    }
    branches.end();
    expanding.pop();
    return out.join('\n');
  };

  const body: string[] = [];
  const top = ['common/header', ...input.parts.flatMap((p) => p.chunks)];
  for (const name of top) {
    if (included.has(name)) continue;
    included.add(name);
    const text = expand(name, 'the scene', 0);
    order.push(name);
    body.push(`// ---- ${name}\n${text.replace(/\n+$/, '')}`);
  }

  // Booleans become 1/0 rather than defined/undefined: GLSL ES rejects an undefined name in `#if`.
  const defineLines = [...defines.entries()].map(([k, v]) =>
    input.language === 'glsl' ? `#define ${k} ${v === true ? 1 : v === false ? 0 : v}` : `const ${k} = ${v};`,
  );

  if (!wgsl)
    return {
      language: input.language,
      source: [...defineLines, ...body].join('\n') + '\n',
      chunks: order,
      uniforms,
    };
  const uniformDecls = [...decls.entries()].map(([name, type]) => ({ name, type }));
  const struct = uniformDecls.length
    ? [
        'struct Uniforms {',
        ...uniformDecls.map((d) => `  ${d.name}: ${d.type},`),
        '}',
        '@group(0) @binding(0) var<uniform> u: Uniforms;',
      ]
    : [];
  return {
    language: input.language,
    source: [...defineLines, ...struct, ...body].join('\n') + '\n',
    chunks: order,
    uniforms,
    uniformDecls,
  };
}

type DefineValue = string | number | boolean;

/** A define's names in a WGSL type (`array<vec4f, F_ROOT_COUNT>`) replaced by their values. */
function substituteDefines(text: string, defines: ReadonlyMap<string, DefineValue>): string {
  return text.replace(/[A-Za-z_]\w*/g, (word) => {
    const value = defines.get(word);
    return value === undefined || typeof value === 'boolean' ? word : String(value);
  });
}

/**
 * The conditional branches of one WGSL chunk, decided from the defines as the chunk is read: a stack of
 * (this branch taken, some branch of this group taken). Undefined names fail, as GLSL ES makes them fail.
 */
class Branches {
  readonly #stack: { taken: boolean; any: boolean; outer: boolean }[] = [];
  constructor(
    readonly defines: ReadonlyMap<string, DefineValue>,
    readonly chunk: string,
  ) {}

  get active(): boolean {
    const top = this.#stack[this.#stack.length - 1];
    return top === undefined || (top.outer && top.taken);
  }

  /** Handles a conditional line; false for any other line. */
  directive(line: string): boolean {
    const m = /^\s*#(if|elif|else|endif)\b\s*(.*?)\s*(\/\/.*)?$/.exec(line);
    if (!m) return false;
    const [, kind, expression] = m;
    const top = this.#stack[this.#stack.length - 1];
    if (kind === 'if') {
      const outer = this.active;
      const taken = outer && this.#test(expression!);
      this.#stack.push({ taken, any: taken, outer });
      return true;
    }
    if (!top) throw new ShaderAssemblyError(`#${kind} without #if in ${this.chunk}`);
    if (kind === 'elif') {
      top.taken = top.outer && !top.any && this.#test(expression!);
      top.any ||= top.taken;
    } else if (kind === 'else') {
      top.taken = top.outer && !top.any;
      top.any = true;
    } else this.#stack.pop();
    return true;
  }

  end(): void {
    if (this.#stack.length) throw new ShaderAssemblyError(`#if without #endif in ${this.chunk}`);
  }

  #test(expression: string): boolean {
    try {
      return (
        evaluateCondition(expression, (name) => {
          const value = this.defines.get(name);
          if (value === undefined) throw new ShaderAssemblyError(`${name} is not defined`);
          const n = value === true ? 1 : value === false ? 0 : Number(value);
          if (Number.isNaN(n)) throw new ShaderAssemblyError(`${name} is not a number (${value})`);
          return n;
        }) !== 0
      );
    } catch (error) {
      const why = error instanceof Error ? error.message : String(error);
      throw new ShaderAssemblyError(`#if ${expression} in ${this.chunk}: ${why}`);
    }
  }
}

/** A preprocessor condition: integers, names, ( ), ! and the C comparison and logic operators. */
export function evaluateCondition(expression: string, value: (name: string) => number): number {
  const tokens =
    expression.match(/\d+(?:\.\d*)?(?:e[+-]?\d+)?|[A-Za-z_]\w*|&&|\|\||[=!<>]=|[()!<>]|\S/gi) ?? [];
  let at = 0;
  const peek = () => tokens[at];
  const next = () => tokens[at++];
  const primary = (): number => {
    const t = next();
    if (t === undefined) throw new ShaderAssemblyError('unexpected end of condition');
    if (t === '!') return primary() === 0 ? 1 : 0;
    if (t === '(') {
      const v = or();
      if (next() !== ')') throw new ShaderAssemblyError('missing )');
      return v;
    }
    if (/^\d/.test(t)) return Number(t);
    if (/^[A-Za-z_]/.test(t)) return value(t);
    throw new ShaderAssemblyError(`unexpected ${t}`);
  };
  const compare = (): number => {
    let v = primary();
    for (let op = peek(); op && /^(==|!=|<=|>=|<|>)$/.test(op); op = peek()) {
      next();
      const w = primary();
      v = Number(
        op === '=='
          ? v === w
          : op === '!='
            ? v !== w
            : op === '<='
              ? v <= w
              : op === '>='
                ? v >= w
                : op === '<'
                  ? v < w
                  : v > w,
      );
    }
    return v;
  };
  const and = (): number => {
    let v = compare();
    while (peek() === '&&') {
      next();
      const w = compare();
      v = Number(v !== 0 && w !== 0);
    }
    return v;
  };
  const or = (): number => {
    let v = and();
    while (peek() === '||') {
      next();
      const w = and();
      v = Number(v !== 0 || w !== 0);
    }
    return v;
  };
  const v = or();
  if (at !== tokens.length) throw new ShaderAssemblyError(`unexpected ${tokens[at]}`);
  return v;
}
