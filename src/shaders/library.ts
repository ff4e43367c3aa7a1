/**
 * Every shader chunk, by name (`fractal/mandelbrot`) and language. Only renderer modules import this, so
 * the chunk text loads with the GPU code, never for a Canvas2D scene.
 */
const glsl = import.meta.glob('./**/*.glsl', { query: '?raw', import: 'default', eager: true }) as Record<
  string,
  string
>;
const wgsl = import.meta.glob('./**/*.wgsl', { query: '?raw', import: 'default', eager: true }) as Record<
  string,
  string
>;

export type ShaderLanguage = 'glsl' | 'wgsl';
export type ChunkLibrary = Readonly<Record<string, string>>;

function byName(files: Record<string, string>, ext: string): ChunkLibrary {
  const out: Record<string, string> = {};
  for (const [path, text] of Object.entries(files)) out[path.slice(2, -ext.length)] = text;
  return out;
}

export const chunkLibraries: Readonly<Record<ShaderLanguage, ChunkLibrary>> = {
  glsl: byName(glsl, '.glsl'),
  wgsl: byName(wgsl, '.wgsl'),
};
