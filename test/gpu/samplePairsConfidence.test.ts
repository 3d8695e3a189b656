/**
 * An automatic pair's confidence reaches the estimator: `pairConfidence` on a pair's sampler
 * patches becomes its `PairInput.confidence` (the fusion's weight multiplier, as
 * `estimate --auto` gives it), a tapped pair without it gets none, and a value outside (0, 1] is
 * refused when the patches are set. No GPU: the pairs are read from a hand-filled sample.
 */
import { describe, expect, it } from 'vitest';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import { SamplePairs } from '../../src/gpu/samplePairs.js';
import { createSampleResult, setVisibility } from '../../src/gpu/sampleResult.js';
import { preparePatches, type SamplerPatch } from '../../src/gpu/samplerPatch.js';

const disc = (x: number) => ({
  type: 'disc' as const,
  center: [x, 0, -2] as [number, number, number],
  normal: [0, 1, 0] as [number, number, number],
  radius_m: 0.2,
});

function patches(confidence: number | undefined): SamplerPatch[] {
  const extra = confidence === undefined ? {} : { pairConfidence: confidence };
  return [
    { id: 'a-lit', label: 'lit', pair: 'a', shape: disc(0), ...extra },
    { id: 'a-shadow', label: 'shadow', pair: 'a', shape: disc(1), ...extra },
    { id: 'b-lit', label: 'lit', pair: 'b', shape: disc(2) },
    { id: 'b-shadow', label: 'shadow', pair: 'b', shape: disc(3) },
  ];
}

/** Both pairs measured: lit 0.5, shadow 0.1 (β = 0.2), 400 robust pixels of σ 0.01 each. */
function readPairs(confidence: number | undefined): SamplePairs {
  const prepared = preparePatches(patches(confidence), 16);
  const result = createSampleResult(prepared);
  for (const p of result.patches) {
    setVisibility(p, 'visible');
    const s = p.statistics;
    const value = p.label === 'lit' ? 0.5 : 0.1;
    s.pixelCount = s.validPixelCount = s.robustPixelCount = 400;
    for (let c = 0; c < 3; c++) {
      s.mean[c] = s.robustMean[c] = value;
      s.standardDeviation[c] = 0.01;
    }
  }
  const pairs = new SamplePairs(prepared);
  expect(pairs.read(result)).toBe(true);
  return pairs;
}

describe("the sampler's pairs carry an automatic pair's confidence", () => {
  it('passes pairConfidence to PairInput.confidence, and none for a pair without it', () => {
    const pairs = readPairs(0.25).pairs;
    expect(pairs.map((p) => p.id)).toEqual(['a', 'b']);
    expect(pairs[0]!.confidence).toBe(0.25);
    expect('confidence' in pairs[1]!).toBe(false);
  });

  it("weighs the pair by it in the estimate: equal pairs' shares 0.25 : 1", () => {
    const input = (pairs: SamplePairs) => ({
      pairs: pairs.pairs,
      sunDirectionWorld: [0, 0.8, 0.6] as [number, number, number],
      frameMeanLuminance: 0.3,
    });
    const weighted = estimateDaylight(input(readPairs(0.25)));
    expect(weighted.status).toBe('ok');
    // Identical measurements: the fusion's shares are the confidences' (JCGM inverse variance × 0.25 and × 1).
    expect(weighted.pairs[0]!.weight / weighted.pairs[1]!.weight).toBeCloseTo(0.25, 9);
    const plain = estimateDaylight(input(readPairs(undefined)));
    expect(plain.pairs[0]!.weight / plain.pairs[1]!.weight).toBeCloseTo(1, 9);
  });

  it('refuses a confidence outside (0, 1] when the patches are set', () => {
    for (const bad of [0, -0.1, 1.5, NaN])
      expect(() => preparePatches(patches(bad), 16), String(bad)).toThrow(
        /pairConfidence .* is not in \(0, 1\]/,
      );
  });
});
