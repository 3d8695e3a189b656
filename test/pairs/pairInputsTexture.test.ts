// What proposalsPairInputs adds for the fusion (src/pairs/pairInputs.ts): each input carries its
// proposal's confidence, and each region its correlated texture variance with one α pooled over
// every proposal's regions (src/estimate/regionTexture.ts) — the same numbers proposalPairInput
// gives when handed them, so `estimate --recording --auto` (autoFramePairs), `estimate --auto`
// (src/cli/autoPairs.ts) and the library agree.
// The synthetic ground's texture is value noise on 12-px and 3-px cells (syntheticGround.ts), correlated
// far beyond a pixel, so its regions' means must carry more variance than their pixel noise.
import { describe, expect, it } from 'vitest';
import { pairsTextureVariances } from '../../src/estimate/regionTexture.js';
import {
  proposalPairInput,
  proposalsPairInputs,
  regionFullResolutionIndices,
} from '../../src/pairs/pairInputs.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { autoPairs } from '../../src/cli/autoPairs.js';
import { CONCRETE, ellipseDistance, renderScene, RED_BRICK } from './syntheticGround.js';

describe('proposalsPairInputs: confidence and correlated texture', () => {
  const scene = renderScene(
    {
      width: 480,
      height: 320,
      materialAt: (x) => (x < 240 ? CONCRETE : RED_BRICK),
      shadowDistancePx: ellipseDistance(240, 160, 150, 80),
      penumbraPx: 4,
      exposure: 3.8,
      seed: 5,
    },
    [CONCRETE, RED_BRICK],
  );
  const result = proposePairs({ image: scene.image });

  it('gives each input its proposal’s confidence and the pooled texture variances', () => {
    expect(result.status).toBe('ok');
    expect(result.proposals.length).toBeGreaterThanOrEqual(2);
    const inputs = proposalsPairInputs(result, scene.image);
    const pooled = pairsTextureVariances(
      scene.image,
      result.proposals.map((p) => ({
        lit: regionFullResolutionIndices(p.lit, result.analysis),
        shadow: regionFullResolutionIndices(p.shadow, result.analysis),
      })),
    );
    expect(pooled.alpha).toBeGreaterThanOrEqual(0);
    expect(pooled.alpha).toBeLessThan(1); // correlated texture: averages out more slowly than white
    inputs.forEach((input, i) => {
      expect(input.confidence).toBe(result.proposals[i]!.confidence);
      expect(input.lit.correlatedTextureVariance).toBe(pooled.pairs[i]!.lit);
      expect(input.shadow.correlatedTextureVariance).toBe(pooled.pairs[i]!.shadow);
      // Beyond the white pixel noise (cv²/N) of the same region: the texture is not white.
      const cv = input.lit.standardDeviation![1] / input.lit.meanLinear[1];
      expect(input.lit.correlatedTextureVariance!).toBeGreaterThan((cv * cv) / input.lit.pixelCount!);
    });
  });

  it('gives `estimate --image --auto` (src/cli/autoPairs.ts) the same confidence and texture terms', () => {
    const library = proposalsPairInputs(result, scene.image);
    const cli = autoPairs(scene.image, {}).pairs.map((p) => p.input);
    expect(cli.length).toBe(library.length);
    cli.forEach((input, i) => {
      expect(input.confidence).toBe(library[i]!.confidence);
      expect(input.lit.correlatedTextureVariance).toBe(library[i]!.lit.correlatedTextureVariance);
      expect(input.shadow.correlatedTextureVariance).toBe(library[i]!.shadow.correlatedTextureVariance);
    });
  });

  it('measures one proposal alone on its own two regions', () => {
    const p = result.proposals[0]!;
    const alone = proposalPairInput(p, scene.image, result.analysis);
    const own = pairsTextureVariances(scene.image, [
      {
        lit: regionFullResolutionIndices(p.lit, result.analysis),
        shadow: regionFullResolutionIndices(p.shadow, result.analysis),
      },
    ]).pairs[0]!;
    expect(alone.lit.correlatedTextureVariance).toBe(own.lit);
    expect(alone.shadow.correlatedTextureVariance).toBe(own.shadow);
    expect(alone.confidence).toBe(p.confidence);
  });
});
