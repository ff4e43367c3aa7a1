import { parseDec } from '../../core/decimal.ts';

/**
 * Arbitrary precision on native BigInt: fixed point with `bits` fractional bits (value = raw / 2^bits), and
 * exact conversions from the document's decimal strings. Native BigInt needs no wasm download; its orbit
 * times are in `bench/accuracy.md` (gmp-wasm was not measured against it).
 */

interface DecimalParts {
  readonly negative: boolean;
  /** all significant digits as one integer */
  readonly digits: bigint;
  /** value = digits · 10^exponent10 */
  readonly exponent10: number;
}

export function decimalParts(text: string): DecimalParts {
  const { m, e } = parseDec(text);
  return { negative: m < 0n, digits: m < 0n ? -m : m, exponent10: e };
}

export function bitLength(n: bigint): number {
  if (n < 0n) n = -n;
  if (n === 0n) return 0;
  // hex digits give the length four bits at a time; the leading digit refines it
  const hex = n.toString(16);
  return (hex.length - 1) * 4 + (32 - Math.clz32(parseInt(hex[0]!, 16)));
}

/** Round-to-nearest fixed point of a decimal string. */
export function decimalToFixed(text: string, bits: number): bigint {
  const { negative, digits, exponent10 } = decimalParts(text);
  let raw: bigint;
  if (exponent10 >= 0) raw = (digits * 10n ** BigInt(exponent10)) << BigInt(bits);
  else {
    const den = 10n ** BigInt(-exponent10);
    raw = ((digits << BigInt(bits + 1)) / den + 1n) >> 1n;
  }
  return negative ? -raw : raw;
}

/** Exact double to fixed point (doubles are dyadic, so this loses nothing above 2^-bits). */
export function numberToFixed(value: number, bits: number): bigint {
  if (!Number.isFinite(value)) throw new Error(`expected a finite number, got ${value}`);
  if (value === 0) return 0n;
  const [mant, exp] = frexp(value); // value = mant · 2^exp, mant in [0.5, 1)
  const m = BigInt(Math.round(mant * 2 ** 53));
  const shift = exp - 53 + bits;
  return shift >= 0 ? m << BigInt(shift) : m >> BigInt(-shift);
}

/** Fixed point to the nearest double (underflows to 0 below 1e-308; see `fixedToFloatExp`). */
export function fixedToNumber(raw: bigint, bits: number): number {
  const len = bitLength(raw);
  if (len <= 60) return Number(raw) * 2 ** -bits;
  const shift = len - 60;
  return Number(raw >> BigInt(shift)) * 2 ** (shift - bits);
}

/**
 * A decimal string as hi + lo doubles, hi = Number(text) and lo the nearest double to the rest: the value to
 * ~2^-106 relative while |x| ≥ 2^-1000 (the fixed point's 1200 bits hold lo's digits that far down).
 */
export function decimalToDoubles(text: string): [number, number] {
  const hi = Number(text);
  const bits = 1200;
  return [hi, fixedToNumber(decimalToFixed(text, bits) - numberToFixed(hi, bits), bits)];
}

/** x = mant · 2^exp with mant in [0.5, 1); frexp(0) = [0, 0]. */
export function frexp(x: number): [number, number] {
  if (x === 0 || !Number.isFinite(x)) return [x, 0];
  let exp = Math.max(-1073, Math.floor(Math.log2(Math.abs(x))) + 1);
  let mant = x * 2 ** -exp;
  // log2 can be one off near powers of two, and 2^-exp overflows for subnormals: fix both here
  if (!Number.isFinite(mant)) {
    mant = x * 2 ** 100 * 2 ** -(exp + 100);
  }
  while (Math.abs(mant) < 0.5) {
    mant *= 2;
    exp -= 1;
  }
  while (Math.abs(mant) >= 1) {
    mant /= 2;
    exp += 1;
  }
  return [mant, exp];
}

/** A decimal string as mant · 2^exp (mant in [1, 2)), exact to 53 bits at any exponent (1e-1000 too). */
export function decimalToFloatExp(text: string): { mant: number; exp: number } {
  const { negative, digits, exponent10 } = decimalParts(text);
  if (digits === 0n) return { mant: 0, exp: 0 };
  let q: bigint;
  let shift: number;
  if (exponent10 >= 0) {
    q = digits * 10n ** BigInt(exponent10);
    shift = 0;
  } else {
    const den = 10n ** BigInt(-exponent10);
    shift = bitLength(den) - bitLength(digits) + 64;
    q = (digits << BigInt(shift)) / den;
  }
  const len = bitLength(q);
  const top = len > 60 ? Number(q >> BigInt(len - 60)) * 2 ** -59 : Number(q) * 2 ** -(len - 1);
  const mant = negative ? -top : top;
  return { mant, exp: len - 1 - shift };
}
