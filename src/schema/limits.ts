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
 * Decimal exponents: a coordinate or a view height is below 10^MAX_DECIMAL_EXPONENT in magnitude, a view
 * height at least 10^MIN_DECIMAL_EXPONENT. Renderers read coordinates as doubles (finite below 1.8e308, with room for a
 * view's width around its center) and deep renderers as fixed point (as wide as the depth).
 */
export const MIN_DECIMAL_EXPONENT = -5000;
export const MAX_DECIMAL_EXPONENT = 300;

/**
 * Significant digits of a decimal, none finer than 10^MIN_DIGIT_EXPONENT: a view 1e-N deep needs about N of
 * them. The finest digit sits the guard digits an interpolated keyframe keeps below the deepest view, so
 * every frame between two valid keyframes is valid too (it keeps no digit finer than its keyframes' or than
 * its view's guard digits).
 */
export const MIN_DIGIT_EXPONENT = MIN_DECIMAL_EXPONENT - 100;
export const MAX_DECIMAL_DIGITS = MAX_DECIMAL_EXPONENT - MIN_DIGIT_EXPONENT;

/** The longest decimal text: its digits, a sign, a point, an exponent and some leading zeros or spaces. */
export const MAX_DECIMAL_LENGTH = MAX_DECIMAL_DIGITS + 64;

/** The supported decimal range, as messages quote it. */
export const DECIMAL_RANGE = `a magnitude below 1e${MAX_DECIMAL_EXPONENT}, no digit finer than 1e${MIN_DIGIT_EXPONENT} (view heights from 1e${MIN_DECIMAL_EXPONENT})`;
