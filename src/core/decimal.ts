/**
 * Exact decimal arithmetic on the document's decimal strings: a value is `m · 10^e` with a BigInt mantissa.
 * Deep views need more digits than a double holds, so coordinates travel as decimal strings; view math and
 * the zoom path add small relative offsets (doubles) to deep centers without ever rounding the center to a
 * double, so a view 1e-300 deep pans and zooms as exactly as one at 1.
 */
export interface Dec {
  readonly m: bigint;
  readonly e: number;
}

/** sign, integer digits, fraction digits, exponent; at least one digit is required (checked apart). */
const DECIMAL = /^([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/;

function match(text: string): RegExpExecArray | undefined {
  const found = DECIMAL.exec(text.trim());
  return found && (found[2] !== '' || (found[3] ?? '') !== '') ? found : undefined;
}

/** True for the strings `parseDec` accepts: `1`, `-0.5`, `.25`, `3.`, `1e-300`. */
export function isDecimal(text: string): boolean {
  return match(text) !== undefined;
}

export function parseDec(text: string): Dec {
  const found = match(text);
  if (!found) throw new Error(`not a decimal number: "${text}"`);
  const [, sign, int, frac = '', exp = '0'] = found;
  const m = BigInt(int! + frac || '0');
  return normalize({ m: sign === '-' ? -m : m, e: Number(exp) - frac.length });
}

/** The shortest decimal that reads back as the same double. */
export function decFromNumber(value: number): Dec {
  if (!Number.isFinite(value)) throw new Error(`not a finite number: ${value}`);
  return parseDec(String(value));
}

/** Strips trailing zeros so equal values have one representation. */
function normalize(d: Dec): Dec {
  if (d.m === 0n) return { m: 0n, e: 0 };
  let { m, e } = d;
  while (m % 10n === 0n) {
    m /= 10n;
    e += 1;
  }
  return { m, e };
}

function pow10(n: number): bigint {
  return 10n ** BigInt(n);
}

export function addDec(a: Dec, b: Dec): Dec {
  const e = Math.min(a.e, b.e);
  return normalize({ m: a.m * pow10(a.e - e) + b.m * pow10(b.e - e), e });
}

export function subDec(a: Dec, b: Dec): Dec {
  return addDec(a, negDec(b));
}

export function mulDec(a: Dec, b: Dec): Dec {
  return normalize({ m: a.m * b.m, e: a.e + b.e });
}

export function negDec(a: Dec): Dec {
  return { m: -a.m, e: a.e };
}

/** Rounds to a multiple of 10^exponent, halves away from zero. */
export function roundDec(a: Dec, exponent: number): Dec {
  if (a.e >= exponent) return a;
  const div = pow10(exponent - a.e);
  const negative = a.m < 0n;
  const abs = negative ? -a.m : a.m;
  let q = abs / div;
  if ((abs % div) * 2n >= div) q += 1n;
  return normalize({ m: negative ? -q : q, e: exponent });
}

function absDigits(m: bigint): string {
  return (m < 0n ? -m : m).toString();
}

/** Decimal exponent of the leading digit (0 for 1.x, −3 for 0.001x); 0 for zero. */
export function magnitude(a: Dec): number {
  return a.m === 0n ? 0 : a.e + absDigits(a.m).length - 1;
}

export function roundSignificant(a: Dec, digits: number): Dec {
  if (a.m === 0n) return a;
  return roundDec(a, magnitude(a) - digits + 1);
}

/**
 * `auto`: plain notation when it is short, scientific otherwise (deep scales like 1e-300); `plain`: always
 * plain, as the keyframe blend writes centers.
 */
export function formatDec(a: Dec, notation: 'auto' | 'plain' = 'auto'): string {
  if (a.m === 0n) return '0';
  const negative = a.m < 0n;
  const digits = absDigits(a.m);
  const sign = negative ? '-' : '';
  const plain = notation === 'plain';
  if (a.e >= 0) {
    if (plain || a.e <= 6) return sign + digits + '0'.repeat(a.e);
  } else {
    const point = digits.length + a.e;
    if (point > 0) return `${sign}${digits.slice(0, point)}.${digits.slice(point)}`;
    if (plain || -point <= 6) return `${sign}0.${'0'.repeat(-point)}${digits}`;
  }
  const exp = magnitude(a);
  const mantissa = digits.length > 1 ? `${digits[0]}.${digits.slice(1)}` : digits;
  return `${sign}${mantissa}e${exp}`;
}

export function decToNumber(a: Dec): number {
  return Number(formatDec(a));
}

export function compareDec(a: Dec, b: Dec): number {
  const d = subDec(a, b).m;
  return d < 0n ? -1 : d > 0n ? 1 : 0;
}

/**
 * log10 of |value| of a decimal string, finite far beyond the double range (1e-1000, say), where parsing
 * to a double would underflow; −Infinity for zero.
 */
export function decimalLog10(text: string): number {
  const d = parseDec(text);
  if (d.m === 0n) return -Infinity;
  const digits = absDigits(d.m);
  // the leading digits as a number in [1, 10): a double holds 17 of them
  return magnitude(d) + Math.log10(Number(`${digits[0]}.${digits.slice(1, 17)}0`));
}

/** 10^x as a decimal string in scientific form with 17 significant digits. */
export function formatLog10(x: number): string {
  let exponent = Math.floor(x);
  let mantissa = 10 ** (x - exponent);
  if (mantissa >= 10) {
    mantissa /= 10;
    exponent++;
  }
  const m = formatDec(parseDec(mantissa.toPrecision(17)));
  return exponent === 0 ? m : `${m}e${exponent}`;
}
