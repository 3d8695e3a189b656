/**
 * The public shapes of automatic lit/shadow pairs (issue 10): what `proposePairs` takes and gives.
 *
 * Coordinates: pixels from the top-left corner, x (u) right, y (v) down, as everywhere in lumbra.
 * "Analysis" pixels belong to the downsampled image the method works on (≤ `analysisMaxSidePx` on
 * the long side, each analysis pixel the box mean of a `blockPx` × `blockPx` block of the input);
 * "full" pixels belong to the input image.
 */
import type { OccluderPolygon } from '../geometry/planeSkyVisibility.js';
import type { Vec3 } from '../math/vec3.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import type { PixelRect } from '../radiometry/patchStatistics.js';
import type { Rgb } from '../radiometry/rgb.js';
import type { CameraIntrinsics, GroundPlane } from '../recording/manifest.js';

/**
 * How the camera sees the ground plane, when that is known (AR, camera mode with tilt):
 * - `camera`: the pinhole camera (camera-to-world 4×4, column-major, three.js convention: the camera
 *   looks down its −z, y up) and the ground plane in the world frame;
 * - `homography`: H (3×3, row-major) mapping a ground-plane point (x east, z south, metres, on the
 *   plane y = 0 of the world frame) to homogeneous full-resolution pixels: [u·w, v·w, w] = H·[x, z, 1].
 */
export type GroundView =
  | {
      kind: 'camera';
      /** Camera-to-world 4×4 matrix, 16 numbers, column-major (RecordingCamera.world_from_camera). */
      worldFromCamera: readonly number[];
      intrinsics: CameraIntrinsics;
      plane: GroundPlane;
    }
  | { kind: 'homography'; pixelFromGround: readonly number[] };

export interface ProposePairsInput {
  /** The frame, linear RGB, any size (LinearImage of src/radiometry). */
  image: LinearImage;
  /** ŝ, unit vector toward the sun, world frame (y up). Used with `groundView`: shadows fall away from it. */
  sunDirectionWorld?: Readonly<Vec3>;
  /** The camera's view of the ground plane; with it, regions off the ground are not proposed. */
  groundView?: GroundView;
  /** Only this rectangle (full-resolution pixels) is searched. Default: the whole image. */
  regionOfInterest?: PixelRect;
  /**
   * Known planar surfaces other than the ground (AR planes, a recording's `planes`: walls, boxes,
   * a bank), world frame; needs a `camera` ground view. Pixels whose ray meets one of them before
   * the ground plane see that surface, not the ground, and are not proposed (groundMask.ts).
   */
  occludersWorld?: readonly OccluderPolygon[];
}

export interface ProposePairsOptions {
  /** Long side of the analysis image, pixels. The input is box-filtered down by an integer block. */
  analysisMaxSidePx: number;
  /** At most this many proposals are returned (best first). */
  maxProposals: number;
  /** Analysis pixels eroded from every region's boundary (penumbra, edge mixing, JPEG ringing). */
  erosionPx: number;
  /** A region smaller than this many analysis pixels after erosion is not proposed. */
  minRegionPx: number;
  /**
   * Linear level below which a pixel is near black (no measurement: noise and code steps). Default
   * 4 codes of 8-bit sRGB (linear 0.0012).
   */
  nearBlackLinear: number;
  /** Proposals with a confidence below this are dropped. */
  minConfidence: number;
}

/** Why nothing (or something) was proposed. */
export type ProposalStatus =
  /** At least one proposal. */
  | 'ok'
  /** Not a LinearImage, a size of zero, a region of interest outside the image, non-finite options. */
  | 'invalid-input'
  /** Too few analysis pixels to segment (the image or the region of interest is tiny). */
  | 'image-too-small'
  /** Most finite pixels are near black: no signal to measure a shadow in. */
  | 'image-too-dark'
  /** Most pixels are clipped: no measurement of the lit ground. */
  | 'clipped'
  /** Most pixels are NaN or ∞ (a broken decoder, garbage). */
  | 'non-finite-pixels'
  /** No region darker than its surroundings in the way a sun shadow is. */
  | 'no-shadow-found'
  /** Shadow candidates exist, but none has lit ground of the same material next to it. */
  | 'no-matching-lit-ground';

/** One factor behind a confidence, in [0, 1]; the confidence is their product. */
export interface ConfidenceReason {
  /** A short stable key, e.g. 'material-match', 'global-consistency', 'size', 'blueness'. */
  factor: string;
  /** This factor's value in [0, 1] (1: no doubt from it). */
  value: number;
  /** A sentence with the numbers behind it. */
  note: string;
}

/** One side of a proposal: a region of the image. */
export interface ProposedRegion {
  /** Row-major indices (y·analysisWidth + x) of the analysis pixels in the region, ascending (eroded). */
  analysisPixelIndices: Uint32Array;
  /** Its bounding box in full-resolution pixels. */
  boundingBoxPx: PixelRect;
  /** Its outline (convex hull of its pixels' corners) in full-resolution pixels [u, v], in order. */
  outlinePx: [number, number][];
  /** Mean linear RGB over the region's valid analysis pixels. */
  meanLinear: Rgb;
  /** Valid analysis pixels that entered the mean. */
  pixelCount: number;
}

export interface PairProposal {
  /** 'auto-1', 'auto-2', … by rank. */
  id: string;
  /** The shadowed region and the lit region of the same material. */
  shadow: ProposedRegion;
  lit: ProposedRegion;
  /** β_c = P'_c / P_c, the shadow-to-lit ratio per channel of the two regions' means (Eq. 12). */
  beta: Rgb;
  /** In [0, 1]; the product of `reasons`' values. */
  confidence: number;
  reasons: ConfidenceReason[];
}

export interface AnalysisGeometry {
  /** Analysis image size, pixels. */
  width: number;
  height: number;
  /** Full-resolution pixels per analysis pixel along each axis (an integer ≥ 1). */
  blockPx: number;
  /** Full-resolution image size. */
  fullWidth: number;
  fullHeight: number;
}

export interface PairProposals {
  status: ProposalStatus;
  /** One sentence for people: what was found, or why nothing was. */
  reason: string;
  /** Ranked best first; empty unless status is 'ok'. */
  proposals: PairProposal[];
  /** analysis.width × analysis.height, 1 where the method judges the ground to be in sun shadow. */
  shadowMask: Uint8Array;
  analysis: AnalysisGeometry;
  /** The β shared by the shadows (the global mode), zeros when there is none. */
  consensusBeta: Rgb;
}

export const DEFAULT_PROPOSE_PAIRS_OPTIONS: Readonly<ProposePairsOptions> = Object.freeze({
  analysisMaxSidePx: 320,
  maxProposals: 4,
  erosionPx: 2,
  minRegionPx: 24,
  nearBlackLinear: 0.0012,
  minConfidence: 0.05,
});
