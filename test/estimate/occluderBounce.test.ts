/**
 * The estimate's term for light reflected by known real surfaces (src/estimate/occluderBounce.ts,
 * occluderBounceEstimate.ts), on patches made from a known light with the wall's light in them:
 * - the ground term against the closed-form form factor: a finite wall of uniform radiance L
 *   beside a level patch gives it ρ_g·F·L with F Howell's perpendicular-rectangle factor (Howell,
 *   Mengüç, Daun & Siegel, "A Catalog of Radiation Heat Transfer Configuration Factors": plane
 *   element to a perpendicular rectangle with one edge in its plane), and Eq. 6/7 then hold for
 *   the patch less that: the estimate recovers the light it was made from;
 * - without the term the wall's light is read as sun (the bias bench/augment measures);
 * - off (no `occluderRadiance`, or no surfaces) the estimate is the same floats as without it;
 * - surfaces out of view, modelled: the fixed point of estimateDaylightWithSurfaces is the light
 *   the patches were made from when the wall is lit as the model says (a vertical Lambertian wall:
 *   sun by n·ŝ, half the sky, half the ground).
 */
import { describe, expect, it } from 'vitest';
import { estimateDaylight, type EstimateInput } from '../../src/estimate/estimateDaylight.js';
import { seenSurfaceRadiance } from '../../src/estimate/occluderBounce.js';
import { estimateDaylightWithSurfaces } from '../../src/estimate/occluderBounceEstimate.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';
import { occluderFormFactors } from '../../src/geometry/occluderFormFactors.js';
import type { Vec3 } from '../../src/math/vec3.js';
import type { Rgb } from '../../src/radiometry/rgb.js';

function perpendicularCorner(b: number, h: number, d: number): number {
  const X = h / b;
  const Y = d / b;
  const r = Math.sqrt(X * X + Y * Y);
  return (Math.atan(1 / Y) - (Y / r) * Math.atan(1 / r)) / (2 * Math.PI);
}

const RHO_G = 0.3;
// The sun 40° from the zenith, toward −z (the wall's sunny side faces it).
const Z = (40 * Math.PI) / 180;
const SUN: Vec3 = [0, Math.cos(Z), -Math.sin(Z)];
const E_SUN: Rgb = [2.4, 2.2, 1.9];
// A white-balanced frame (Eq. 9): level open ground's irradiance (n·ŝ)·E⊥sun + E⊥sky is grey.
const E_SKY: Rgb = [0, 1, 2].map((c) => 2.4 - Math.cos(Z) * E_SUN[c]!) as Rgb;
const [B, H, D] = [1.5, 2.5, 0.85];
/** A wall b wide and h high in the plane z = 0, x ∈ [0, b]: the lit patch at z = −d faces its sunny side. */
const WALL = {
  id: 'wall',
  pointsWorld: [
    [0, 0, 0],
    [B, 0, 0],
    [B, H, 0],
    [0, H, 0],
  ] as Vec3[],
};
const LIT_POINT: Vec3 = [0, 0, -D];
const SHADOW_POINT: Vec3 = [0, 0, D];
const UP: Vec3 = [0, 1, 0];
const L_SUNNY: Rgb = [0.55, 0.5, 0.45];
const L_SHADED: Rgb = [0.08, 0.09, 0.11];

const rgb = (f: (c: number) => number): Rgb => [f(0), f(1), f(2)];

/** The patch pair the wall's light is in: Eq. 6 and 7 plus ρ_g·F·L. */
function pairWithWall(lSunny: Readonly<Rgb>, lShaded: Readonly<Rgb>, f: number): PairInput {
  const ns = SUN[1];
  return {
    id: 'a',
    lit: {
      meanLinear: rgb(
        (c) => (RHO_G / Math.PI) * (ns * E_SUN[c]! + (1 - f) * E_SKY[c]!) + RHO_G * f * lSunny[c]!,
      ),
    },
    shadow: { meanLinear: rgb((c) => (RHO_G / Math.PI) * (1 - f) * E_SKY[c]! + RHO_G * f * lShaded[c]!) },
    skyVisibilityLit: 1 - f,
    skyVisibilityShadow: 1 - f,
  };
}

const input = (pairs: PairInput[]): EstimateInput => ({
  pairs,
  sunDirectionWorld: SUN,
  frameMeanLuminance: 0.2,
  groundAlbedo: RHO_G,
});

describe('occluderRadiance: the light of known real surfaces', () => {
  it('the ground term is ρ_g·F·L with F the closed-form form factor, and the estimate recovers the light', () => {
    const f = perpendicularCorner(B, H, D);
    const lit = occluderFormFactors(LIT_POINT, UP, [WALL]).occluders;
    const shadow = occluderFormFactors(SHADOW_POINT, UP, [WALL]).occluders;
    expect(lit).toHaveLength(1);
    expect(lit[0]!.formFactor).toBeCloseTo(f, 12);
    const fromLit = seenSurfaceRadiance([{ formFactor: lit[0]!.formFactor, radianceLinear: L_SUNNY }]);
    const fromShadow = seenSurfaceRadiance([{ formFactor: shadow[0]!.formFactor, radianceLinear: L_SHADED }]);
    for (let c = 0; c < 3; c++) {
      expect(fromLit[c]).toBeCloseTo(f * L_SUNNY[c]!, 12);
      expect(fromShadow[c]).toBeCloseTo(f * L_SHADED[c]!, 12);
    }
    const pair = pairWithWall(L_SUNNY, L_SHADED, f);
    const e = estimateDaylight(input([{ ...pair, occluderRadiance: { lit: fromLit, shadow: fromShadow } }]));
    expect(e.status).toBe('ok');
    expect(e.scaleSource).toBe('ground-albedo');
    for (let c = 0; c < 3; c++) {
      expect(e.sunIrradiance[c]! / E_SUN[c]!).toBeCloseTo(1, 9);
      expect(e.skyIrradiance[c]! / E_SKY[c]!).toBeCloseTo(1, 9);
      // The ground's radiance stays the patches' as measured (what the bounce light takes).
      expect(e.groundRadianceLit[c]).toBe(pair.lit.meanLinear[c]);
    }
    // Without the term the sunny wall's light is read as sun.
    const plain = estimateDaylight(input([pair]));
    expect(plain.sunIrradiance[1]! / E_SUN[1]).toBeGreaterThan(1.05);
  });

  it('off: no occluderRadiance, or none seen, is the estimate without it, float for float', () => {
    // With the fusion's per-pair terms (confidence, texture variance, pixel noise), which the
    // corrected copy must carry: two pairs, so that the weights' shares show them.
    const base = pairWithWall(L_SUNNY, L_SHADED, 0.1);
    const spread = {
      pixelCount: 400,
      standardDeviation: [0.01, 0.01, 0.01] as Rgb,
      correlatedTextureVariance: 1e-4,
    };
    const pair: PairInput = {
      ...base,
      confidence: 0.5,
      lit: { ...base.lit, ...spread },
      shadow: { ...base.shadow, ...spread },
    };
    const second: PairInput = { ...pairWithWall(L_SUNNY, L_SHADED, 0.1), id: 'b' };
    const zeroed: PairInput = { ...pair, occluderRadiance: { lit: [0, 0, 0], shadow: [0, 0, 0] } };
    const plain = estimateDaylight(input([pair, second]));
    const zero = estimateDaylight(input([zeroed, second]));
    const none = estimateDaylightWithSurfaces(input([pair, second]), [undefined, undefined]);
    const empty = estimateDaylightWithSurfaces(input([pair, second]), [{ lit: [], shadow: [] }, undefined]);
    expect(plain.pairs[0]!.weight).toBeLessThan(plain.pairs[1]!.weight);
    for (const other of [zero, none.estimate, empty.estimate]) {
      for (let c = 0; c < 3; c++) {
        expect(Object.is(other.sunIrradiance[c], plain.sunIrradiance[c])).toBe(true);
        expect(Object.is(other.skyIrradiance[c], plain.skyIrradiance[c])).toBe(true);
      }
      expect(other.pairs[0]!.ratio).toEqual(plain.pairs[0]!.ratio);
      expect(other.pairs[0]!.ratioSigma).toEqual(plain.pairs[0]!.ratioSigma);
      expect(other.pairs.map((p) => p.weight)).toEqual(plain.pairs.map((p) => p.weight));
      expect(other.whiteBalanceConstant).toBe(plain.whiteBalanceConstant);
      expect(other.warnings).toEqual(plain.warnings);
    }
    expect(none.iterations).toBe(1);
    // Planes far away (nothing of them above the patches' horizon): nothing seen.
    expect(
      occluderFormFactors(LIT_POINT, UP, [
        { pointsWorld: WALL.pointsWorld.map((p) => [p[0], p[1] - 10, p[2]] as Vec3) },
      ]).occluders,
    ).toEqual([]);
  });

  it('needs the ground albedo (a warning, the term left out); malformed: the pair is invalid input', () => {
    const pair = {
      ...pairWithWall(L_SUNNY, L_SHADED, 0.1),
      occluderRadiance: { lit: L_SUNNY, shadow: L_SHADED },
    };
    const noAlbedo = estimateDaylight({ pairs: [pair], sunDirectionWorld: SUN, frameMeanLuminance: 0.2 });
    const plain = estimateDaylight({
      pairs: [pairWithWall(L_SUNNY, L_SHADED, 0.1)],
      sunDirectionWorld: SUN,
      frameMeanLuminance: 0.2,
    });
    expect(noAlbedo.warnings.some((w) => /occluderRadiance needs the ground's albedo/.test(w))).toBe(true);
    expect(noAlbedo.sunIrradiance).toEqual(plain.sunIrradiance);
    for (const bad of [
      { lit: [0.1, 0.1], shadow: [0, 0, 0] },
      { lit: [0, 0, 0], shadow: [Number.NaN, 0, 0] },
      { lit: [-1, 0, 0], shadow: [0, 0, 0] },
      'wall',
    ]) {
      const e = estimateDaylight(input([{ ...pair, occluderRadiance: bad as never }]));
      expect(e.status).toBe('no-valid-pair');
      expect(e.pairs[0]!.status).toBe('invalid-input');
      expect(e.pairs[0]!.reason).toMatch(/occluderRadiance/);
      expect(Number.isFinite(e.sunIrradiance[0])).toBe(true);
    }
    // Overestimated: more light taken off the shadow patch than it has.
    const over = estimateDaylight(
      input([{ ...pair, occluderRadiance: { lit: [0, 0, 0], shadow: [10, 10, 10] } }]),
    );
    expect(over.pairs[0]!.status).toBe('shadow-too-dark');
    expect(over.pairs[0]!.reason).toMatch(/is that light overestimated/);
  });

  it('modelled surfaces: the fixed point is the light the patches were made from', () => {
    // A vertical plaster wall (ρ_w = 0.5), Lambertian, lit as the model has it: the sunny face
    // by n·ŝ·E⊥sun, half the sky, and half a ground of the lit patch's radiance P; the shaded face
    // by half the sky and half a ground of (P + P')/2. P and P' hold ρ_g·F·L, so (P, L_sunny) and
    // (P', L_shaded) are each a 2 × 2 linear system, solved here by hand.
    const rhoW = 0.5;
    const f = perpendicularCorner(B, H, D);
    const nsWall = Math.sin(Z); // the sunny face's normal (0, 0, −1) against ŝ
    const ns = SUN[1];
    const P: number[] = [];
    const Ps: number[] = [];
    const Lsun: number[] = [];
    const Lsh: number[] = [];
    for (let c = 0; c < 3; c++) {
      const a = (rhoW / Math.PI) * (nsWall * E_SUN[c]! + 0.5 * E_SKY[c]!); // L_sunny = a + ½ρ_w·P
      const b = (RHO_G / Math.PI) * (ns * E_SUN[c]! + (1 - f) * E_SKY[c]!); // P = b + ρ_g·F·L_sunny
      P[c] = (b + RHO_G * f * a) / (1 - 0.5 * rhoW * RHO_G * f);
      Lsun[c] = a + 0.5 * rhoW * P[c]!;
      // L_shaded = a' + ¼ρ_w·(P + P'),  P' = b' + ρ_g·F·L_shaded
      const a2 = (rhoW / Math.PI) * 0.5 * E_SKY[c]! + 0.25 * rhoW * P[c]!;
      const b2 = (RHO_G / Math.PI) * (1 - f) * E_SKY[c]!;
      Ps[c] = (b2 + RHO_G * f * a2) / (1 - 0.25 * rhoW * RHO_G * f);
      Lsh[c] = a2 + 0.25 * rhoW * Ps[c]!;
    }
    const pair: PairInput = {
      id: 'a',
      lit: { meanLinear: P as Rgb },
      shadow: { meanLinear: Ps as Rgb },
      skyVisibilityLit: 1 - f,
      skyVisibilityShadow: 1 - f,
    };
    const seen = (point: Vec3) =>
      occluderFormFactors(point, UP, [WALL]).occluders.map((o) => ({
        formFactor: o.formFactor,
        seenSideNormalWorld: o.seenSideNormalWorld,
        albedo: rhoW,
      }));
    const r = estimateDaylightWithSurfaces(
      input([pair]),
      [{ lit: seen(LIT_POINT), shadow: seen(SHADOW_POINT) }],
      {
        tolerance: 1e-12,
        maxIterations: 40,
      },
    );
    expect(r.converged).toBe(true);
    for (let c = 0; c < 3; c++) {
      expect(r.estimate.sunIrradiance[c]! / E_SUN[c]!).toBeCloseTo(1, 8);
      expect(r.estimate.skyIrradiance[c]! / E_SKY[c]!).toBeCloseTo(1, 8);
      expect(r.pairs[0]!.occluderRadiance!.lit[c]! / (f * Lsun[c]!)).toBeCloseTo(1, 8);
      expect(r.pairs[0]!.occluderRadiance!.shadow[c]! / (f * Lsh[c]!)).toBeCloseTo(1, 8);
    }
    // The measured radiances instead: one estimate, no iteration.
    const measured = estimateDaylightWithSurfaces(input([pair]), [
      {
        lit: seen(LIT_POINT).map((s) => ({ ...s, radianceLinear: Lsun as Rgb })),
        shadow: seen(SHADOW_POINT).map((s) => ({ ...s, radianceLinear: Lsh as Rgb })),
      },
    ]);
    expect(measured.iterations).toBe(1);
    expect(measured.estimate.sunIrradiance[1]! / E_SUN[1]).toBeCloseTo(1, 9);
  });
});
