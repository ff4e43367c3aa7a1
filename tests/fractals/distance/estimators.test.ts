import { describe, expect, it } from 'vitest';
import { juliabulb, mandelbulb } from '../../../src/fractals/distance/bulb.ts';
import { kaleidoscopicIFS } from '../../../src/fractals/distance/kaleidoscopicIFS.ts';
import { mandelbox } from '../../../src/fractals/distance/mandelbox.ts';
import { mengerSponge } from '../../../src/fractals/distance/mengerSponge.ts';
import { quaternionJulia } from '../../../src/fractals/distance/quaternionJulia.ts';
import { bruteDistance, pointsNearSurface, sphereDirections, type Membership } from './bruteForce.ts';

/*
 * Each distance estimator against the set it estimates, given independently by a membership test written
 * from the definition (the orbit stays within the bailout for all iterations; the ternary digits; the leaf
 * balls). At points near the surface, the brute-force distance (least bisected crossing over 160 directions)
 * bounds how far the estimate may be off: above it means the marcher can tunnel (the step factor must cover
 * it), far below it means the marcher crawls.
 */

/** White–Nylander power with latitude θ, written from the paper's mapping. */
function bulbInside(power: number, iterations: number, bailout: number, c?: readonly number[]): Membership {
  return (px, py, pz) => {
    let [x, y, z] = [px, py, pz];
    const [cx, cy, cz] = c ?? [px, py, pz];
    for (let n = 0; n < iterations; n++) {
      const rho = Math.hypot(x, y, z);
      if (rho > bailout) return false;
      const theta = rho === 0 ? 0 : Math.asin(z / rho);
      const phi = Math.atan2(y, x);
      const rn = rho ** power;
      [x, y, z] = [
        rn * Math.cos(power * theta) * Math.cos(power * phi) + cx,
        rn * Math.cos(power * theta) * Math.sin(power * phi) + cy,
        rn * Math.sin(power * theta) + cz,
      ];
    }
    return Math.hypot(x, y, z) <= bailout;
  };
}

function mandelboxInside(
  scale: number,
  limit: number,
  minR: number,
  fixedR: number,
  iterations: number,
  bailout: number,
): Membership {
  const reflect = (v: number) => (v > limit ? 2 * limit - v : v < -limit ? -2 * limit - v : v);
  return (cx, cy, cz) => {
    let [x, y, z] = [cx, cy, cz];
    for (let n = 0; n < iterations; n++) {
      [x, y, z] = [reflect(x), reflect(y), reflect(z)];
      const r = Math.hypot(x, y, z);
      const k = r < minR ? (fixedR / minR) ** 2 : r < fixedR ? (fixedR / r) ** 2 : 1;
      [x, y, z] = [scale * k * x + cx, scale * k * y + cy, scale * k * z + cz];
      if (Math.hypot(x, y, z) > bailout) return false;
    }
    return true;
  };
}

function quaternionInside(c: readonly number[], w: number, iterations: number, bailout: number): Membership {
  return (x, y, z) => {
    let q = [x, y, z, w];
    for (let n = 0; n < iterations; n++) {
      const [a, b, cc, d] = q as [number, number, number, number];
      q = [a * a - b * b - cc * cc - d * d + c[0]!, 2 * a * b + c[1]!, 2 * a * cc + c[2]!, 2 * a * d + c[3]!];
      if (Math.hypot(...q) > bailout) return false;
    }
    return true;
  };
}

/** In the cube, and at no level m < iterations are two or more ternary digits of the cell a 1. */
function mengerInside(iterations: number): Membership {
  return (x, y, z) => {
    if (Math.max(Math.abs(x), Math.abs(y), Math.abs(z)) > 1) return false;
    const u = [(x + 1) / 2, (y + 1) / 2, (z + 1) / 2];
    for (let m = 0; m < iterations; m++) {
      const ones = u.filter((v) => Math.floor(v * 3 ** (m + 1)) % 3 === 1).length;
      if (ones >= 2) return false;
    }
    return true;
  };
}

/** Union of the leaf balls of the Sierpiński tetrahedron: 4ⁿ centres from the contractions toward the vertices. */
function sierpinskiInside(scale: number, iterations: number, radius: number): Membership {
  const vertices = [
    [1, 1, 1],
    [-1, -1, 1],
    [1, -1, -1],
    [-1, 1, -1],
  ];
  let centres = [[0, 0, 0]];
  for (let n = 0; n < iterations; n++) {
    // One more fold level: every centre c becomes v·(s−1)/s + c/s for each vertex v.
    centres = centres.flatMap((c) =>
      vertices.map((v) => v.map((vi, k) => (vi * (scale - 1) + c[k]!) / scale)),
    );
  }
  const r = radius * scale ** -iterations;
  return (x, y, z) => centres.some((c) => Math.hypot(x - c[0]!, y - c[1]!, z - c[2]!) <= r);
}

const directions = sphereDirections(160);

interface Case {
  name: string;
  de: (x: number, y: number, z: number) => number;
  inside: Membership;
  radius: number;
  offsets: number[];
  /** the estimate may exceed the brute-force distance by at most this factor */
  over: number;
  /** and must be at least this fraction of it */
  under: number;
}

const cases: Case[] = [
  {
    name: 'mandelbulb power 8',
    de: mandelbulb.distance(mandelbulb.schema.parse({ type: 'mandelbulb' })),
    inside: bulbInside(8, 10, 2),
    radius: 1.5,
    offsets: [0.01, 0.03, 0.1],
    over: 1.25,
    under: 0.05,
  },
  {
    name: 'juliabulb',
    de: juliabulb.distance(juliabulb.schema.parse({ type: 'juliabulb', iterations: 20 })),
    inside: bulbInside(8, 20, 2, [-0.6, 0.5, -0.3]),
    radius: 1.6,
    offsets: [0.01, 0.03, 0.1],
    // The analytic bulb estimate is not a strict bound: it overshoots by up to ~1.7 here, which is what the
    // ray marcher's step factor is for.
    over: 1.8,
    under: 0.2,
  },
  {
    name: 'mandelbox scale -1.5',
    de: mandelbox.distance(mandelbox.schema.parse({ type: 'mandelbox', iterations: 30 })),
    inside: mandelboxInside(-1.5, 1, 0.5, 1, 30, 100),
    radius: 4,
    offsets: [0.01, 0.03, 0.1],
    over: 1.05,
    under: 0.2,
  },
  {
    name: 'quaternion Julia',
    de: quaternionJulia.distance(quaternionJulia.schema.parse({ type: 'quaternionJulia' })),
    inside: quaternionInside([-0.2, 0.6, 0.2, 0.2], 0, 12, 4),
    radius: 2,
    offsets: [0.01, 0.03, 0.1],
    over: 1.25,
    under: 0.1,
  },
  {
    name: 'Menger sponge level 3',
    de: mengerSponge.distance({ type: 'mengerSponge', iterations: 3 }),
    inside: mengerInside(3),
    radius: 2,
    offsets: [0.005, 0.02, 0.05],
    over: 1.02,
    under: 0.5,
  },
  {
    name: 'Sierpiński tetrahedron (KIFS) level 4',
    de: kaleidoscopicIFS.distance(
      kaleidoscopicIFS.schema.parse({ type: 'kaleidoscopicIFS', iterations: 4, bailout: 1e6 }),
    ),
    inside: sierpinskiInside(2, 4, 1),
    radius: 2,
    offsets: [0.005, 0.02, 0.05],
    over: 1.02,
    under: 0.5,
  },
];

describe('distance estimators against brute-force surface distances', () => {
  for (const c of cases) {
    it(c.name, () => {
      const points = pointsNearSurface(c.inside, c.radius, c.offsets, 24, 7);
      expect(points.length).toBe(24);
      const ratios = points.map(({ p, bound }) => {
        const truth = bruteDistance(c.inside, p, directions, bound * 1.001, 48);
        return c.de(p[0], p[1], p[2]) / Math.min(truth, bound);
      });
      for (const r of ratios) {
        expect(r).toBeLessThanOrEqual(c.over);
        expect(r).toBeGreaterThanOrEqual(c.under);
      }
    });
  }
});
