import {
  cdfAdd,
  cdfDiv,
  cdfMul,
  cdfSqr,
  df64Add,
  df64Div,
  df64Mul,
  df64Sqr,
  splitDouble,
  type ComplexDf64,
  type Df64,
  type Df64Map,
} from '../../../precision/df64/arithmetic.ts';
import { df64Code, type Df64Code, type Df64Op } from './df64.ts';
import { logPower, type NormalForm } from './normalForm.ts';

/**
 * The generated df64 program's step on the CPU: the operations of `df64Code`, each by the CPU mirror of the
 * GLSL function the chunk calls (`precision/df64/arithmetic.ts`), so that tests and benchmarks can check the
 * GPU against it and score df64 where no GPU runs. `df64Pixel` iterates it with this map.
 */
export function formulaDf64Map(form: NormalForm): Df64Map {
  const steps = form.formula.steps.map(df64Code).map(compileDf64);
  return {
    step: (z, c, n) => steps[(n - 1) % steps.length]!(z, c),
    logPower: logPower(form),
  };
}

const ZERO: Df64 = [0, 0];
const neg = (a: Df64): Df64 => [-a[0], -a[1]];

function compileDf64(step: Df64Code): (z: ComplexDf64, c: ComplexDf64) => ComplexDf64 {
  return (z, c) => {
    // values by number, real ones in `reals` and complex ones in `complexes` (the other array has a hole)
    const reals: Df64[] = [];
    const complexes: ComplexDf64[] = [z, c];
    const real = (v: number) => reals[v]!;
    const complex = (v: number) => complexes[v]!;
    const realValue = (op: Df64Op): Df64 => {
      switch (op.op) {
        case 'const':
          return splitDouble(op.re);
        case 'add':
          return df64Add(real(op.a), real(op.b));
        case 'mul':
          return df64Mul(real(op.a), real(op.b));
        case 'div':
          return df64Div(real(op.a), real(op.b));
        case 'sqr':
          return df64Sqr(real(op.a));
        case 'neg':
          return neg(real(op.a));
        case 're':
          return complex(op.a)[0];
        case 'im':
          return complex(op.a)[1];
        case 'abs': {
          const a = real(op.a);
          return a[0] < 0 ? neg(a) : a;
        }
        default:
          throw new Error(`df64 operation ${op.op} has no real value`);
      }
    };
    const complexValue = (op: Df64Op): ComplexDf64 => {
      switch (op.op) {
        case 'const':
          return [splitDouble(op.re), splitDouble(op.im)];
        case 'add':
          return cdfAdd(complex(op.a), complex(op.b));
        case 'mul':
          return cdfMul(complex(op.a), complex(op.b));
        case 'div':
          return cdfDiv(complex(op.a), complex(op.b));
        case 'addReal': {
          const b = complex(op.b);
          return [df64Add(real(op.a), b[0]), b[1]];
        }
        case 'parts':
          return [real(op.a), real(op.b)];
        case 'scale': {
          const [a, b] = [real(op.a), complex(op.b)];
          return [df64Mul(a, b[0]), df64Mul(a, b[1])];
        }
        case 'divReal': {
          const [a, b] = [complex(op.a), real(op.b)];
          return [df64Div(a[0], b), df64Div(a[1], b)];
        }
        case 'sqr':
          return cdfSqr(complex(op.a));
        case 'neg': {
          const a = complex(op.a);
          return [neg(a[0]), neg(a[1])];
        }
        case 'conj': {
          const a = complex(op.a);
          return [a[0], neg(a[1])];
        }
        case 'complex':
          return [real(op.a), ZERO];
        case 'imaginary':
          return [ZERO, real(op.a)];
        case 'timesI': {
          const a = complex(op.a);
          return [neg(a[1]), a[0]];
        }
        default:
          throw new Error(`df64 operation ${op.op} has no complex value`);
      }
    };
    step.code.forEach(({ real: isReal, op }, k) => {
      if (isReal) reals[k + 2] = realValue(op);
      else complexes[k + 2] = complexValue(op);
    });
    return complex(step.result);
  };
}
