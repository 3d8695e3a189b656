/**
 * A seeded PRNG (mulberry32, Tommy Ettinger's 32-bit generator): the same seed gives the same
 * numbers in [0, 1) on every run and machine, for test frames, benchmark workloads and the
 * analytic fixture. Hand-written because it is six lines; `Math.random` cannot be seeded.
 */
export function seededRandom(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
