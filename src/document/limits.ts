/**
 * The largest inputs the app supports, stated once: the schema enforces them for every door (share link,
 * file, command line, panel), the command line quotes them in its messages, and the README lists them.
 */

/** Widest and tallest image, in pixels (PNG export, raw data, the main view's settings). */
export const MAX_IMAGE_SIDE = 65536;

/**
 * Keyframes in one document. A keyframe is a whole scene (its thumbnail, its segment of the animation);
 * 1000 of them at the default 60 frames each make a 33-minute video.
 */
export const MAX_KEYFRAMES = 1000;

/**
 * Significant digits of a decimal coordinate: a view 1e-N deep needs about N of them, and reference orbits
 * grow with the digits (fixed point as wide as the view is deep).
 */
export const MAX_DECIMAL_DIGITS = 5000;

/**
 * Decimal exponents of a coordinate or a view height: |x| is 0 or 10^MIN_DECIMAL_EXPONENT ≤ |x| <
 * 10^MAX_DECIMAL_EXPONENT. Renderers read coordinates as doubles (finite below 1.8e308, with room for a
 * view's width around its center) and deep renderers as fixed point (as wide as the depth).
 */
export const MIN_DECIMAL_EXPONENT = -MAX_DECIMAL_DIGITS;
export const MAX_DECIMAL_EXPONENT = 300;

/** The longest decimal text: its digits, a sign, a point, an exponent and some leading zeros or spaces. */
export const MAX_DECIMAL_LENGTH = MAX_DECIMAL_DIGITS + 64;

/** The supported decimal range, as messages quote it. */
export const DECIMAL_RANGE = `0 or a magnitude from 1e${MIN_DECIMAL_EXPONENT} to below 1e${MAX_DECIMAL_EXPONENT}, at most ${MAX_DECIMAL_DIGITS} digits`;
