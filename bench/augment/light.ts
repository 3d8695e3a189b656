/**
 * The light a row of the augmentation benchmark draws with: lumbra's estimate from the frame's
 * tapped patches with the row's options, or (reference rows) the renderer's own light.
 */
import { estimateDaylight, type DaylightEstimate } from '../../src/estimate/estimateDaylight.js';
import { DEFAULT_SURFACE_ALBEDO } from '../../src/estimate/occluderBounce.js';
import { occluderIrradiance } from '../../src/estimate/occluderIrradiance.js';
import { estimateDaylightWithSurfaces } from '../../src/estimate/occluderBounceEstimate.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';
import { occluderFormFactors } from '../../src/geometry/occluderFormFactors.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import type { RecordingManifest } from '../../src/recording/manifest.js';
import type { PairSample } from '../../src/recording/patchSamples.js';
import {
  frameFaceRadiance,
  manifestPolygons,
  pairSurfacesOfFrame,
} from '../../src/recording/patchSurfaces.js';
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
  /** The catcher's E_occ at the object's foot (rows with `surfaces.catcher`). */
  occluderIrradiance?: Rgb;
  /** … and V*_s there, 1 − the planes' share of the hemisphere (the sky they replace). */
  occluderSkyVisibility?: number;
  /** Estimates the surfaces' fixed point took (rows with `surfaces.estimate`). */
  surfaceIterations?: number;
}

/** What the real-surface rows read of the frame: its planes, pixels and the object's place. */
export interface SurfaceContext {
  image: LinearImage;
  manifest: RecordingManifest;
  frameIndex: number;
  /** The pair samples whose measurements `measured` holds, in the same order. */
  pairSamples: readonly PairSample[];
  /** Where the object stands on the ground (its centre's foot), world. */
  objectFootWorld: Rgb;
}

/**
 * E_occ = π·Σ F_i·L_i at the object's foot (src/estimate/occluderIrradiance.ts): the planes' form
 * factors there, each face's radiance measured in the frame where it shows (as for the patches)
 * else modelled under the estimate.
 */
function occluderIrradianceAt(
  context: SurfaceContext,
  estimate: DaylightEstimate,
  measure: boolean,
  albedo: number | undefined,
): { irradiance: Rgb; skyVisibility: number } {
  const polygons = manifestPolygons(context.manifest);
  const found = occluderFormFactors(context.objectFootWorld, [0, 1, 0], polygons);
  const radianceOf = frameFaceRadiance(context.image, context.manifest, context.frameIndex, { measure });
  const out = occluderIrradiance(
    found.occluders,
    estimate,
    albedo ?? DEFAULT_SURFACE_ALBEDO,
    [0, 0, 0],
    radianceOf,
  );
  return { irradiance: out, skyVisibility: Math.max(0, 1 - found.blocked) };
}
export function lightOf(
  config: AugmentConfiguration,
  measured: PairInput[],
  sun: readonly number[],
  image: Parameters<typeof meanRelativeLuminance>[0],
  facts: SceneFacts,
  eSun: Rgb,
  eSky: Rgb,
  context?: SurfaceContext,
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
  const input = {
    pairs,
    sunDirectionWorld: [sun[0]!, sun[1]!, sun[2]!],
    frameMeanLuminance: meanRelativeLuminance(image),
    ...resolveOptions(config.estimate, facts),
  } as Parameters<typeof estimateDaylight>[0];
  const surfaces = config.surfaces;
  if (surfaces && !context)
    throw new Error(`${config.id}: the real-surface rows need the frame's SurfaceContext`);
  const surfaceAlbedo = typeof surfaces?.albedo === 'function' ? surfaces.albedo(facts) : surfaces?.albedo;
  let iterations: number | undefined;
  let estimate: DaylightEstimate;
  if (surfaces?.estimate && context) {
    const seen = pairSurfacesOfFrame(
      context.image,
      context.manifest,
      context.frameIndex,
      context.pairSamples,
      {
        measure: surfaces.measure,
        ...(surfaceAlbedo !== undefined && { albedo: surfaceAlbedo }),
      },
    );
    const solved = estimateDaylightWithSurfaces(input, seen);
    estimate = solved.estimate;
    iterations = solved.iterations;
  } else estimate = estimateDaylight(input);
  const occluder =
    surfaces?.catcher && context && estimate.hasEstimate
      ? occluderIrradianceAt(context, estimate, surfaces.measure, surfaceAlbedo)
      : null;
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
    ...(occluder && {
      occluderIrradiance: occluder.irradiance,
      occluderSkyVisibility: occluder.skyVisibility,
    }),
    ...(iterations !== undefined && { surfaceIterations: iterations }),
  };
}
