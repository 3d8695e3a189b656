/**
 * The patches a sampler measures, as the user gives them, and what becomes of each per frame.
 *
 * - A world patch (WebXR, recordings) is a disc or convex quad in world coordinates, projected
 *   every frame through that frame's camera pose and intrinsics.
 * - An image patch (camera mode: no pose) is a region drawn on the image, in pixels; with
 *   `track` (the default) it follows the image content by template tracking on the GPU.
 */
import { normalize, type Vec3 } from '../math/vec3.js';
import type { PatchLabel, PatchShape } from '../recording/manifest.js';
import type { ProjectionStatus } from '../recording/projection.js';
import { DEFAULT_DISC_VERTEX_COUNT, patchPolygonWorld, shapeNormalWorld } from '../recording/projection.js';
import { defaultSkyVisibility } from '../recording/patchSamples.js';
import { PatchFootprint } from '../geometry/patchFootprint.js';
import { MAX_PATCHES } from './gpuLayout.js';

export interface SamplerPatchBase {
  /** Unique among the sampler's patches. */
  id: string;
  label: PatchLabel;
  /** The pair id: one lit and one shadow patch each. */
  pair: string;
  /** V_s in [0, 1] (Eq. 6, 7). Default (1 + cos t)/2 for the patch normal's tilt t (1 on level ground). */
  skyVisibility?: number;
  /** Outward normal, world frame; need not be unit length. Default: a world patch's own normal, turned up; an image patch: up. */
  normalWorld?: Readonly<Vec3>;
  /**
   * The pair's confidence in (0, 1] — an automatic proposal's (`PairProposal.confidence`) — passed
   * to the estimator as `PairInput.confidence`, a multiplier of the pair's fusion weight. Give it
   * on both patches of a pair (the lit patch's is used). Default: none (weight as measured).
   */
  pairConfidence?: number;
}

export interface WorldSamplerPatch extends SamplerPatchBase {
  /** World coordinates, metres (the recording format's shapes). */
  shape: PatchShape;
}

export interface ImageSamplerPatch extends SamplerPatchBase {
  /** The outline on the image, (u, v) pairs in pixels from the top-left corner, convex. */
  regionPx: ArrayLike<number>;
  /** The size of the image the outline was drawn on (the frames to come must have it). */
  imageWidth: number;
  imageHeight: number;
  /** Follow the image content (template tracking). Default true; false: a fixed region. */
  track?: boolean;
}

export type SamplerPatch = WorldSamplerPatch | ImageSamplerPatch;

/**
 * Why a patch has (or has no) measurement this frame: the projection's statuses, plus
 * `tracking-lost` (camera mode: the template was not found) and `too-many-pixels` (more pixels
 * than the sampler's atlas holds). `visible` and `partly-outside` are measurements.
 */
export type PatchVisibility = ProjectionStatus | 'tracking-lost' | 'too-many-pixels';

/** Per visibility, the rest of the sentence "the patch …": fixed strings, so that no frame builds one. */
export const PATCH_VISIBILITY_REASONS: Readonly<Record<PatchVisibility, string>> = Object.freeze({
  visible: 'is wholly inside the image',
  'partly-outside': 'is partly outside the image (measured on the part inside)',
  'behind-camera': 'is behind the camera',
  'off-screen': 'is outside the image',
  'too-few-pixels': 'covers too few pixels to measure',
  'tracking-lost': 'is lost: its image template was not found near its last position',
  'too-many-pixels': 'covers more pixels than the sampler holds',
});

export function visibilityIsMeasurement(visibility: PatchVisibility): boolean {
  return visibility === 'visible' || visibility === 'partly-outside';
}

/** A patch made ready for sampling: its footprint, its normal, its sky visibility. */
export interface PreparedPatch {
  readonly source: SamplerPatch;
  readonly isWorld: boolean;
  readonly tracked: boolean;
  readonly footprint: PatchFootprint;
  readonly normalWorld: Vec3;
  /** V_s; PatchSampler.setPatchSkyVisibility changes it (planes found or changed). */
  skyVisibility: number;
  /** Camera mode: the template centre at capture, pixels (integers). */
  readonly anchorPx: [number, number];
}

const UP: Vec3 = [0, 1, 0];

function checkId(patch: SamplerPatch, index: number): void {
  if (typeof patch.id !== 'string' || patch.id === '')
    throw new RangeError(`patch ${index} needs a non-empty string id`);
  if (patch.label !== 'lit' && patch.label !== 'shadow')
    throw new RangeError(`patch "${patch.id}": label must be "lit" or "shadow", got ${String(patch.label)}`);
  if (typeof patch.pair !== 'string') throw new RangeError(`patch "${patch.id}": pair must be a string`);
  const v = patch.skyVisibility;
  if (v !== undefined && !(v >= 0 && v <= 1))
    throw new RangeError(`patch "${patch.id}": skyVisibility ${v} is not in [0, 1]`);
  const confidence = patch.pairConfidence;
  if (confidence !== undefined && !(confidence > 0 && confidence <= 1))
    throw new RangeError(`patch "${patch.id}": pairConfidence ${confidence} is not in (0, 1]`);
}

function preparedNormal(patch: SamplerPatch, own: Vec3 | null): Vec3 {
  const given = patch.normalWorld ? normalize(patch.normalWorld) : null;
  if (patch.normalWorld && given === null)
    throw new RangeError(`patch "${patch.id}": normalWorld has no length`);
  const n = given ?? own ?? [...UP];
  // A shape's winding decides its normal's sign; ground faces the sky.
  if (given === null && n[1] < 0) return [0 - n[0], 0 - n[1], 0 - n[2]];
  return [n[0], n[1], n[2]];
}

/**
 * Validates and prepares a whole patch set (≤ MAX_PATCHES, ids unique), for PatchSampler and
 * WorkerPatchSampler alike. Allocates: call when the patches change, not per frame.
 */
export function preparePatches(
  patches: readonly SamplerPatch[],
  minPixelCount: number,
  discVertexCount = DEFAULT_DISC_VERTEX_COUNT,
): PreparedPatch[] {
  if (patches.length > MAX_PATCHES)
    throw new RangeError(`at most ${MAX_PATCHES} patches, got ${patches.length}`);
  const ids = new Set<string>();
  return patches.map((patch, i) => {
    const p = preparePatch(patch, i, minPixelCount, discVertexCount);
    if (ids.has(p.source.id)) throw new RangeError(`patch id "${p.source.id}" is used twice`);
    ids.add(p.source.id);
    return p;
  });
}

/** Validates and prepares one patch (allocates: call when the patches change, not per frame). */
export function preparePatch(
  patch: SamplerPatch,
  index: number,
  minPixelCount: number,
  discVertexCount = DEFAULT_DISC_VERTEX_COUNT,
): PreparedPatch {
  checkId(patch, index);
  if ('shape' in patch) {
    const polygon = patchPolygonWorld(patch.shape, discVertexCount);
    const normalWorld = preparedNormal(patch, shapeNormalWorld(patch.shape));
    return {
      source: patch,
      isWorld: true,
      tracked: false,
      footprint: new PatchFootprint(polygon),
      normalWorld,
      skyVisibility: patch.skyVisibility ?? defaultSkyVisibility(normalWorld),
      anchorPx: [0, 0],
    };
  }
  const { regionPx, imageWidth, imageHeight } = patch;
  if (
    !Number.isInteger(imageWidth) ||
    !Number.isInteger(imageHeight) ||
    imageWidth <= 0 ||
    imageHeight <= 0
  ) {
    throw new RangeError(`patch "${patch.id}": imageWidth and imageHeight must be positive integers`);
  }
  const points = regionPx.length >> 1;
  if (regionPx.length % 2 !== 0 || points < 3)
    throw new RangeError(`patch "${patch.id}": regionPx needs at least 3 (u, v) pairs`);
  const footprint = PatchFootprint.forPixelOutline(points);
  const status = footprint.setPixelPolygon(regionPx, imageWidth, imageHeight, minPixelCount);
  if (status !== 'visible' && status !== 'partly-outside') {
    throw new RangeError(
      `patch "${patch.id}": the region ${PATCH_VISIBILITY_REASONS[status]} (${footprint.pixelCount} pixels)`,
    );
  }
  const anchorPx: [number, number] = [
    footprint.boxX + Math.floor(footprint.boxWidth / 2),
    footprint.boxY + Math.floor(footprint.boxHeight / 2),
  ];
  const normalWorld = preparedNormal(patch, null);
  return {
    source: patch,
    isWorld: false,
    tracked: patch.track ?? true,
    footprint,
    normalWorld,
    skyVisibility: patch.skyVisibility ?? defaultSkyVisibility(normalWorld),
    anchorPx,
  };
}
