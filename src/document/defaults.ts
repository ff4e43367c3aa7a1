/** The fractal of a keyframe that names none (the schema's default, which migrations must agree with). */
export const DEFAULT_FRACTAL = 'mandelbrot';
