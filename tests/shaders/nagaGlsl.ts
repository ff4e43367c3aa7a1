/**
 * Rewrites an assembled WebGL2 fragment program (GLSL ES 3.00 as three.js compiles it) into the Vulkan-style
 * GLSL 4.50 that naga's GLSL front end reads: a `#version` line, a location on the output, and the loose
 * uniforms gathered into one block (naga accepts uniforms only in blocks). Statements are left untouched, so
 * naga type-checks exactly the code the browser compiles.
 */
export function toNagaGlsl(source: string): string {
  const uniform = /^\s*uniform\s+(\w+)\s+(\w+(?:\s*\[[^\]]+\])?)\s*;.*$/;
  const lines = source.split('\n');
  // A uniform declared in both branches of an #if would repeat: keep one copy of each declaration.
  const members = [
    ...new Set(
      lines.flatMap((line) => {
        const m = uniform.exec(line);
        return m ? [`  ${m[1]} ${m[2]};`] : [];
      }),
    ),
  ];
  const rest = lines
    .filter((line) => !uniform.test(line))
    .map((line) =>
      /^\s*out\s+vec4\s+fragColor\s*;/.test(line) ? 'layout(location = 0) out vec4 fragColor;' : line,
    );
  // Array sizes may be defines (F_ROOT_COUNT), so the block follows the defines, which lead the program.
  const firstCode = rest.findIndex((line) => line.trim() !== '' && !line.startsWith('#define'));
  const block = members.length ? [`layout(set = 0, binding = 0) uniform Uniforms {`, ...members, `};`] : [];
  return ['#version 450', ...rest.slice(0, firstCode), ...block, ...rest.slice(firstCode)].join('\n');
}
