/**
 * The light a row of the augmentation benchmark draws with: lumbra's estimate from the frame's
 * tapped patches with the row's options, or (reference rows) the renderer's own light.
 */
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { resolveOptions, type AugmentConfiguration, type SceneFacts } from './configurations.js';

export interface Light {
  sun: Rgb;
  sky: Rgb;
  status: string;
  /** The estimate's lit and shadow patch radiances (measured, also for the true-light rows). */
  groundLit: Rgb;
  groundShadow: Rgb;
}

export function lightOf(
  config: AugmentConfiguration,
  measured: PairInput[],
  sun: readonly number[],
  image: Parameters<typeof meanRelativeLuminance>[0],
  facts: SceneFacts,
  eSun: Rgb,
  eSky: Rgb,
): Light {
  if (config.light === 'truth') {
    // The true light; the ground radiances (for the bounce) are the patches' measured ones.
    const plain = estimateDaylight({
      pairs: measured,
      sunDirectionWorld: [sun[0]!, sun[1]!, sun[2]!],
      frameMeanLuminance: meanRelativeLuminance(image),
    });
    return {
      sun: eSun,
      sky: eSky,
      status: 'truth',
      groundLit: [...plain.groundRadianceLit] as Rgb,
      groundShadow: [...plain.groundRadianceShadow] as Rgb,
    };
  }
  const pairOptions = resolveOptions(config.pairs, facts);
  const pairs = measured.map((p) => ({ ...p, ...pairOptions }) as PairInput);
  const estimate = estimateDaylight({
    pairs,
    sunDirectionWorld: [sun[0]!, sun[1]!, sun[2]!],
    frameMeanLuminance: meanRelativeLuminance(image),
    ...resolveOptions(config.estimate, facts),
  } as Parameters<typeof estimateDaylight>[0]);
  const ground = {
    groundLit: [...estimate.groundRadianceLit] as Rgb,
    groundShadow: [...estimate.groundRadianceShadow] as Rgb,
  };
  if (!estimate.hasEstimate) return { sun: [0, 0, 0], sky: [0, 0, 0], status: estimate.status, ...ground };
  return {
    sun: [...estimate.sunIrradiance] as Rgb,
    sky: [...estimate.skyIrradiance] as Rgb,
    status: estimate.status,
    ...ground,
  };
}
