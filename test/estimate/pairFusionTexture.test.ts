// The fusion's two terms for automatic pairs against the variance formula (pairAssessment.ts,
// sunSkyRatio.ts): with the sun overhead (n·s = 1, so the sun direction adds no σ) and V = V' = 1,
// pair i's ratio is r = 1/β − 1 and its σ_r = (1/β)·√(cv_lit²/N_lit + t_lit + cv_shadow²/N_shadow
// + t_shadow + m²), with cv the pixels' σ/μ, t each region's correlated texture variance and m the
// 2 % material floor; its weight is confidence / σ_r². Expected values are computed from that
// formula here, not read from lumbra's output. Tolerance 1e-9 relative (a handful of operations).
import { describe, expect, it } from 'vitest';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';
import { DEFAULT_MATERIAL_MISMATCH } from '../../src/estimate/sunSkyRatio.js';
import type { Vec3 } from '../../src/math/vec3.js';

const SUN_OVERHEAD: Vec3 = [0, 1, 0];
const CV = 0.2;

interface Spec {
  ratio: number;
  pixels: number;
  texture?: number;
  confidence?: number;
}

/** A pair on grey ground whose Eq. 8 ratio (V = V' = 1, n·s = 1) is `ratio`: β = 1/(ratio + 1). */
function pair({ ratio, pixels, texture, confidence }: Spec, id: string): PairInput {
  const lit = 0.4;
  const shadow = lit / (ratio + 1);
  const patch = (mean: number) => ({
    meanLinear: [mean, mean, mean] as [number, number, number],
    pixelCount: pixels,
    standardDeviation: [CV * mean, CV * mean, CV * mean] as [number, number, number],
    ...(texture !== undefined && { correlatedTextureVariance: texture }),
  });
  return { id, lit: patch(lit), shadow: patch(shadow), ...(confidence !== undefined && { confidence }) };
}

/** The formula's weight of a pair (unnormalised). */
function expectedWeight({ ratio, pixels, texture = 0, confidence = 1 }: Spec): number {
  const rel2 = 2 * ((CV * CV) / pixels + texture) + DEFAULT_MATERIAL_MISMATCH ** 2;
  const sigma = (ratio + 1) * Math.sqrt(rel2);
  return confidence / (sigma * sigma);
}

const estimate = (specs: Spec[]) =>
  estimateDaylight({
    pairs: specs.map((s, i) => pair(s, `p${i}`)),
    sunDirectionWorld: SUN_OVERHEAD,
    frameMeanLuminance: 0.3,
  });

describe('fusion with correlated texture and confidence', () => {
  it('weighs each pair by confidence / σ_r², σ_r with the regions’ texture variance', () => {
    const specs: Spec[] = [
      { ratio: 5, pixels: 5000, texture: 1e-4, confidence: 0.9 },
      { ratio: 5, pixels: 50, texture: 4e-3, confidence: 0.3 },
      { ratio: 5, pixels: 400, texture: 1e-3 },
    ];
    const e = estimate(specs);
    const w = specs.map(expectedWeight);
    const total = w.reduce((a, b) => a + b, 0);
    e.pairs.forEach((p, i) => {
      expect(p.status).toBe('ok');
      expect(p.weight / (w[i]! / total) - 1).toBeCloseTo(0, 9);
    });
    const sigma = 1 / Math.sqrt(total);
    for (let c = 0; c < 3; c++) {
      expect(e.sunToSkyRatio[c]! / 5 - 1).toBeCloseTo(0, 9);
      expect(e.sunToSkyRatioSigma[c]! / sigma - 1).toBeCloseTo(0, 9);
    }
  });

  it('lets one large pair outweigh three small ones on correlated texture (the slope-grass case)', () => {
    // One large pair at the true ratio 6, three small pairs that agree with each other at 3.5 (an
    // albedo step shared by their neighbourhood). Pixel noise alone: the three outweigh the one.
    const large = { ratio: 6, pixels: 4000 };
    const small = [0, 1, 2].map(() => ({ ratio: 3.5, pixels: 500 }));
    const wPixel = [large, ...small].map((s) => expectedWeight(s));
    expect(wPixel[1]! + wPixel[2]! + wPixel[3]!).toBeGreaterThan(wPixel[0]!); // the median is 3.5
    const before = estimate([large, ...small]);
    expect(before.pairs[0]!.status).toBe('inconsistent');
    expect(before.sunToSkyRatio[0]!).toBeLessThan(3.6);

    // With each region's texture variance (large regions average it out, small ones do not) and
    // the proposals' confidences, the weighted median is the large pair's ratio.
    const withTerms: Spec[] = [
      { ...large, texture: 2e-4, confidence: 0.7 },
      { ...small[0]!, texture: 5e-3, confidence: 0.3 },
      { ...small[1]!, texture: 5e-3, confidence: 0.15 },
      { ...small[2]!, texture: 5e-3, confidence: 0.06 },
    ];
    const w = withTerms.map(expectedWeight);
    expect(w[0]!).toBeGreaterThan(w[1]! + w[2]! + w[3]!);
    const after = estimate(withTerms);
    expect(after.pairs[0]!.status).toBe('ok');
    // The small pairs are 2.5 from the median 6, inside 3·hypot(σ_r, 15 % of 6): none is flagged,
    // and the fused ratio is the formula's weighted mean.
    const sigmaSmall = 4.5 * Math.sqrt(2 * ((CV * CV) / 500 + 5e-3) + DEFAULT_MATERIAL_MISMATCH ** 2);
    expect(2.5).toBeLessThan(3 * Math.hypot(sigmaSmall, 0.15 * 6));
    const mean = (6 * w[0]! + 3.5 * (w[1]! + w[2]! + w[3]!)) / w.reduce((a, b) => a + b, 0);
    for (let c = 0; c < 3; c++) expect(after.sunToSkyRatio[c]! / mean - 1).toBeCloseTo(0, 9);
  });

  it('leaves a pair without the terms exactly as a texture of 0 and a confidence of 1 leave it', () => {
    const plain = estimate([
      { ratio: 4, pixels: 300 },
      { ratio: 4.4, pixels: 90 },
    ]);
    const explicit = estimate([
      { ratio: 4, pixels: 300, texture: 0, confidence: 1 },
      { ratio: 4.4, pixels: 90, texture: 0, confidence: 1 },
    ]);
    expect(explicit.sunToSkyRatio).toEqual(plain.sunToSkyRatio);
    expect(explicit.sunToSkyRatioSigma).toEqual(plain.sunToSkyRatioSigma);
    expect(explicit.pairs.map((p) => p.weight)).toEqual(plain.pairs.map((p) => p.weight));
  });

  it('rejects a confidence outside (0, 1] and a texture variance that is negative or not finite', () => {
    for (const confidence of [0, -0.1, 1.2, Number.NaN]) {
      const e = estimate([{ ratio: 4, pixels: 300, confidence }]);
      expect(e.pairs[0]!.status).toBe('invalid-input');
      expect(e.pairs[0]!.reason).toMatch(/confidence/);
    }
    for (const texture of [-1e-3, Number.NaN, Number.POSITIVE_INFINITY]) {
      const e = estimate([{ ratio: 4, pixels: 300, texture }]);
      expect(e.pairs[0]!.status).toBe('invalid-input');
      expect(e.pairs[0]!.reason).toMatch(/texture variance/);
    }
  });
});
