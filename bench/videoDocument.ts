/**
 * The video benchmarks' animation: 3 s at 30 fps, 1280×720, a zoom from the full view into the seahorse
 * valley (256 iterations), H.264 at 8 Mbit/s. `bench:video` exports it through both encoders and
 * `bench:webgpu` on both backends.
 */
export const VIDEO_FPS = 30;
export const VIDEO_SECONDS = 3;

export const VIDEO_DOCUMENT = {
  // Two keyframes FPS·SECONDS − 1 frames apart: FPS·SECONDS frames in all.
  settings: {
    width: 1280,
    height: 720,
    fps: VIDEO_FPS,
    framesPerKeyframe: VIDEO_FPS * VIDEO_SECONDS - 1,
    bitrate: 8_000_000,
  },
  keyframes: [
    {
      fractal: { type: 'mandelbrot', iterations: 256 },
      render: { method: 'complexPlot', center: ['-0.5', '0'], scale: '2.5' },
    },
    {
      fractal: { type: 'mandelbrot', iterations: 256 },
      render: { method: 'complexPlot', center: ['-0.7453', '0.1127'], scale: '0.01' },
      easing: 'smooth',
    },
  ],
} as const;
