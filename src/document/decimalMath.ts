/**
 * Exact decimal arithmetic on the document's decimal strings: a value is `m · 10^e` with a BigInt mantissa.
 * View math adds small relative offsets (doubles) to deep centers without ever rounding the center to a
 * double, so a view 1e-300 deep pans as exactly as one at 1.
 */
export interface Dec {
  readonly m: bigint;
  readonly e: number;
}

const DECIMAL = /^([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/;

export function parseDec(text: string): Dec {
  const match = DECIMAL.exec(text.trim());
  if (!match || (match[2] === '' && (match[3] ?? '') === ''))
    throw new Error(`not a decimal number: "${text}"`);
  const [, sign, int, frac = '', exp = '0'] = match;
  const digits = (int! + frac).replace(/^0+(?=\d)/, '');
  const m = BigInt(digits || '0');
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

/** Number of digits of |m|. */
function digitCount(m: bigint): number {
  return (m < 0n ? -m : m).toString().length;
}

/** Decimal exponent of the leading digit (0 for 1.x, −3 for 0.001x); 0 for zero. */
export function magnitude(a: Dec): number {
  return a.m === 0n ? 0 : a.e + digitCount(a.m) - 1;
}

export function roundSignificant(a: Dec, digits: number): Dec {
  if (a.m === 0n) return a;
  return roundDec(a, magnitude(a) - digits + 1);
}

/** Plain notation when it is short, scientific otherwise (deep scales like 1e-300). */
export function formatDec(a: Dec): string {
  if (a.m === 0n) return '0';
  const negative = a.m < 0n;
  const digits = (negative ? -a.m : a.m).toString();
  const sign = negative ? '-' : '';
  if (a.e >= 0) {
    if (a.e <= 6) return sign + digits + '0'.repeat(a.e);
  } else {
    const point = digits.length + a.e;
    if (point > 0) return `${sign}${digits.slice(0, point)}.${digits.slice(point)}`;
    if (-point <= 6) return `${sign}0.${'0'.repeat(-point)}${digits}`;
  }
  const exp = magnitude(a);
  const mantissa = digits.length > 1 ? `${digits[0]}.${digits.slice(1)}` : digits;
  return `${sign}${mantissa}e${exp}`;
}

export function decToNumber(a: Dec): number {
  return Number(formatDec(a));
}

export function compareDec(a: Dec, b: Dec): number {
  const d = addDec(a, negDec(b)).m;
  return d < 0n ? -1 : d > 0n ? 1 : 0;
}
