/**
 * The real surfaces a recording's patches see, for the estimate's occluder term
 * (src/estimate/occluderBounce.ts): per patch, each plane's share F_i of its hemisphere (averaged
 * over the patch as its V_s is, patchSkyVisibility.ts) and the side it sees; per plane side, its
 * radiance measured from the frame where the frame shows it (the robust mean of its pixels, like
 * a patch), else left to be modelled from the estimate (occluderBounceEstimate.ts).
 *
 * A measured face counts only with enough pixels and almost none clipped: a clipped face's mean
 * is too low by an unknown amount (a sunlit white wall over dark asphalt clips at the exposure
 * the ground sets), and the model is then the better guess.
 */
import { firstHitPolygonMap, planeFacePixels } from '../geometry/planeFacePixels.js';
import { occluderFormFactors } from '../geometry/occluderFormFactors.js';
import type { OccluderPolygon } from '../geometry/planeSkyVisibility.js';
import { cameraOfRecording } from '../geometry/camera.js';
import type { Vec3 } from '../math/vec3.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import { patchStatistics } from '../radiometry/patchStatistics.js';
import type { Rgb } from '../radiometry/rgb.js';
import type { PairSurfaces, PatchSurface } from '../estimate/occluderBounceEstimate.js';
import type { PatchShape, RecordingManifest } from './manifest.js';
import type { PairSample, PatchSample } from './patchSamples.js';
import { shapeQuadrature } from './patchSkyVisibility.js';

export interface PatchSurfacesOptions {
  /** Measure the faces the frame shows (default true); false: model every face. */
  measure?: boolean;
  /** A measured face needs this many pixels (after the one-pixel erosion). Default 16. */
  minPixelCount?: number;
  /** … and at most this share of them clipped. Default 0.02. */
  maxClippedFraction?: number;
  /** The albedo a modelled face is given (default: occluderBounce.ts' DEFAULT_SURFACE_ALBEDO). */
  albedo?: number;
}

/** The planes' polygons, as the geometry takes them. */
export function manifestPolygons(manifest: Pick<RecordingManifest, 'planes'>): OccluderPolygon[] {
  return (manifest.planes ?? []).map((p) => ({ id: p.id, pointsWorld: p.polygon }));
}

/** F_i and the seen side of every plane a patch sees, averaged over its shape. */
export function patchSurfaceFormFactors(
  shape: PatchShape,
  normalWorld: Readonly<Vec3>,
  polygons: readonly OccluderPolygon[],
): { index: number; formFactor: number; seenSideNormalWorld: Vec3 }[] {
  const byIndex = new Map<number, { index: number; formFactor: number; seenSideNormalWorld: Vec3 }>();
  for (const { point, weight } of shapeQuadrature(shape, normalWorld)) {
    for (const o of occluderFormFactors(point, normalWorld, polygons).occluders) {
      const entry = byIndex.get(o.index);
      // A patch lies on one side of a plane that does not cut through it: one seen side.
      if (entry) entry.formFactor += weight * o.formFactor;
      else
        byIndex.set(o.index, {
          index: o.index,
          formFactor: weight * o.formFactor,
          seenSideNormalWorld: o.seenSideNormalWorld,
        });
    }
  }
  return [...byIndex.values()].sort((a, b) => a.index - b.index);
}

/** A plane side's radiance in one frame (camera-linear), or null when the frame does not show it usably. */
export type FaceRadiance = (planeIndex: number, seenSideNormalWorld: Readonly<Vec3>) => Rgb | null;

/**
 * The radiance of the plane sides frame `frameIndex` shows: the robust mean of their pixels
 * (planeFacePixels.ts), null for a side out of view, too small or clipped (or always, with
 * `measure: false`). Computes the frame's ray casts once, on first use; caches per side.
 */
export function frameFaceRadiance(
  image: LinearImage,
  manifest: RecordingManifest,
  frameIndex: number,
  options: PatchSurfacesOptions = {},
): FaceRadiance {
  const polygons = manifestPolygons(manifest);
  const frame = manifest.frames[frameIndex];
  if (frame === undefined) throw new RangeError(`frame ${frameIndex} does not exist`);
  const camera = cameraOfRecording(frame.camera);
  const measure = options.measure ?? true;
  const minPixels = options.minPixelCount ?? 16;
  const maxClipped = options.maxClippedFraction ?? 0.02;
  let hitMap: Int32Array | null = null;
  const measured = new Map<string, Rgb | null>();
  return (index, side) => {
    if (!measure || polygons[index] === undefined) return null;
    const key = `${index}:${side[0].toFixed(6)},${side[1].toFixed(6)},${side[2].toFixed(6)}`;
    const known = measured.get(key);
    if (known !== undefined) return known;
    hitMap ??= firstHitPolygonMap(camera, polygons);
    const pixels = planeFacePixels(camera, polygons, index, side, hitMap);
    let value: Rgb | null = null;
    if (pixels.length >= minPixels) {
      const s = patchStatistics(image, pixels);
      if (s.clippedFraction <= maxClipped && s.robustPixelCount >= minPixels)
        value = [...s.robustMean] as Rgb;
    }
    measured.set(key, value);
    return value;
  };
}

/** The surfaces one patch shape sees, with each side's measured radiance where there is one. */
export function patchSurfaces(
  shape: PatchShape,
  normalWorld: Readonly<Vec3>,
  polygons: readonly OccluderPolygon[],
  radianceOf: FaceRadiance,
  albedo?: number,
): PatchSurface[] {
  return patchSurfaceFormFactors(shape, normalWorld, polygons).map((f) => {
    const radiance = radianceOf(f.index, f.seenSideNormalWorld);
    return {
      planeIndex: f.index,
      formFactor: f.formFactor,
      seenSideNormalWorld: f.seenSideNormalWorld,
      ...(radiance !== null && { radianceLinear: radiance }),
      ...(albedo !== undefined && { albedo }),
    };
  });
}

/**
 * The surfaces each pair's patches see in frame `frameIndex` (`pairs[i]` → result[i]): undefined
 * for a pair with an image patch (no world shape) or when the manifest has no planes.
 */
export function pairSurfacesOfFrame(
  image: LinearImage,
  manifest: RecordingManifest,
  frameIndex: number,
  pairs: readonly PairSample[],
  options: PatchSurfacesOptions = {},
): (PairSurfaces | undefined)[] {
  const polygons = manifestPolygons(manifest);
  if (polygons.length === 0) return pairs.map(() => undefined);
  const radianceOf = frameFaceRadiance(image, manifest, frameIndex, options);
  const shapes = new Map(manifest.patches.map((p) => [p.id, p.shape]));
  const surfacesOf = (sample: PatchSample): PatchSurface[] | null => {
    const shape = shapes.get(sample.id);
    return shape === undefined
      ? null
      : patchSurfaces(shape, sample.normalWorld, polygons, radianceOf, options.albedo);
  };
  return pairs.map((pair) => {
    const lit = surfacesOf(pair.lit);
    const shadow = surfacesOf(pair.shadow);
    return lit === null || shadow === null ? undefined : { lit, shadow };
  });
}
