/**
 * Automatic lit/shadow pairs (issue 10): finds sun shadows on the ground and lit ground of the same
 * material beside them, with no taps. See docs/auto-pairs.md for the method and its equations.
 * Never throws: every way of finding nothing is a typed status with a sentence.
 */
import {
  DEFAULT_PROPOSE_PAIRS_OPTIONS,
  type AnalysisGeometry,
  type PairProposals,
  type ProposePairsInput,
  type ProposePairsOptions,
} from './proposal.js';
import {
  analysisBlockPx,
  makeAnalysisImage,
  PIXEL_CLIPPED,
  PIXEL_NEAR_BLACK,
  PIXEL_NON_FINITE,
  PIXEL_OUTSIDE_ROI,
  PIXEL_VALID,
  type AnalysisImage,
} from './analysisImage.js';
import { dot, UP_WORLD } from '../math/vec3.js';
import { empty, findPairs } from './findPairs.js';
import { groundMask, prepareOccluders } from './groundMask.js';

/** Fewer analysis pixels than this cannot hold a shadow, its lit surroundings and an erosion. */
const MIN_ANALYSIS_PIXELS = 16 * 16;

function checkOptions(options: ProposePairsOptions): string | null {
  for (const [name, value] of Object.entries(options)) {
    if (typeof value !== 'number' || !Number.isFinite(value) || value < 0)
      return `option ${name} must be a finite number ≥ 0, got ${String(value)}`;
  }
  if (options.analysisMaxSidePx < 16)
    return `analysisMaxSidePx must be at least 16, got ${options.analysisMaxSidePx}`;
  return null;
}

/** Shares of the analysis pixels by flag, of those inside the region of interest. */
function flagShares(a: AnalysisImage): {
  valid: number;
  clipped: number;
  dark: number;
  nonFinite: number;
  inside: number;
} {
  const counts = new Int32Array(5);
  const flags = a.flag;
  for (let p = 0; p < flags.length; p++) counts[flags[p]!] = counts[flags[p]!]! + 1;
  const inside = a.flag.length - counts[PIXEL_OUTSIDE_ROI]!;
  const share = (k: number) => (inside > 0 ? counts[k]! / inside : 0);
  return {
    valid: share(PIXEL_VALID),
    clipped: share(PIXEL_CLIPPED),
    dark: share(PIXEL_NEAR_BLACK),
    nonFinite: share(PIXEL_NON_FINITE),
    inside,
  };
}

/**
 * Proposes lit/shadow pairs of the same material in `input.image`, ranked best first, and a shadow
 * mask of the analysis image.
 */
export function proposePairs(
  input: ProposePairsInput,
  options: Partial<ProposePairsOptions> = {},
): PairProposals {
  const noGeometry: AnalysisGeometry = { width: 0, height: 0, blockPx: 1, fullWidth: 0, fullHeight: 0 };
  const opts: ProposePairsOptions = { ...DEFAULT_PROPOSE_PAIRS_OPTIONS, ...options };
  const optionError = checkOptions(opts);
  if (optionError) return empty('invalid-input', optionError, noGeometry);
  const image = input !== null && typeof input === 'object' ? input.image : undefined;
  if (
    !image ||
    typeof image !== 'object' ||
    !Number.isInteger(image.width) ||
    !Number.isInteger(image.height) ||
    image.width <= 0 ||
    image.height <= 0 ||
    !(image.data instanceof Float32Array) ||
    image.data.length !== image.width * image.height * 3 ||
    !(image.clipThresholdLinear > 0)
  ) {
    return empty(
      'invalid-input',
      'the input is not a LinearImage (positive integer size, width×height×3 floats, a clip threshold > 0)',
      noGeometry,
    );
  }
  const blockPx = analysisBlockPx(image.width, image.height, opts.analysisMaxSidePx);
  const geometry: AnalysisGeometry = {
    width: Math.ceil(image.width / blockPx),
    height: Math.ceil(image.height / blockPx),
    blockPx,
    fullWidth: image.width,
    fullHeight: image.height,
  };
  const roi = input.regionOfInterest;
  if (roi) {
    const { x, y, w, h } = roi;
    if (
      ![x, y, w, h].every(Number.isFinite) ||
      w <= 0 ||
      h <= 0 ||
      x < 0 ||
      y < 0 ||
      x + w > image.width ||
      y + h > image.height
    ) {
      return empty(
        'invalid-input',
        `the region of interest ${x},${y},${w},${h} is empty or outside the ${image.width}×${image.height} image`,
        geometry,
      );
    }
  }
  // Scratch buffers: the analysis image lives only for this call (its result holds none of it).
  const analysis = makeAnalysisImage(image, opts.analysisMaxSidePx, opts.nearBlackLinear, roi, true);
  const shares = flagShares(analysis);
  if (shares.inside < MIN_ANALYSIS_PIXELS)
    return empty(
      'image-too-small',
      `only ${shares.inside} analysis pixels to search (at least ${MIN_ANALYSIS_PIXELS} needed)`,
      geometry,
    );
  if (shares.nonFinite > 0.5)
    return empty(
      'non-finite-pixels',
      `${(100 * shares.nonFinite).toFixed(0)} % of the image is NaN or infinite`,
      geometry,
    );
  if (shares.clipped > 0.5)
    return empty(
      'clipped',
      `${(100 * shares.clipped).toFixed(0)} % of the image is clipped: the lit ground is not measured`,
      geometry,
    );
  if (shares.dark > 0.5)
    return empty(
      'image-too-dark',
      `${(100 * shares.dark).toFixed(0)} % of the image is near black`,
      geometry,
    );
  let groundOnly: Uint8Array | null = null;
  const occluders =
    input.occludersWorld === undefined
      ? []
      : prepareOccluders(
          input.occludersWorld,
          input.groundView?.kind === 'camera' ? input.groundView.plane : undefined,
        );
  if (typeof occluders === 'string') return empty('invalid-input', occluders, geometry);
  if (occluders.length > 0 && input.groundView?.kind !== 'camera')
    return empty(
      'invalid-input',
      'occluders need a camera ground view (pose, intrinsics and plane): a homography gives no ray to test them against',
      geometry,
    );
  if (input.groundView) {
    groundOnly = groundMask(
      input.groundView,
      geometry.width,
      geometry.height,
      blockPx,
      image.width,
      image.height,
      occluders,
    );
    if (!groundOnly)
      return empty(
        'invalid-input',
        'the ground view is malformed (a 4×4 camera matrix, intrinsics and a plane, or a 3×3 homography, all finite)',
        geometry,
      );
  }
  const sun = input.sunDirectionWorld;
  if (sun !== undefined) {
    if (!Array.isArray(sun) || sun.length !== 3 || !sun.every(Number.isFinite) || Math.hypot(...sun) === 0)
      return empty('invalid-input', 'the sun direction must be three finite numbers, not all zero', geometry);
    const up = input.groundView?.kind === 'camera' ? input.groundView.plane.normal : UP_WORLD;
    if (dot(sun, up) <= 0)
      return empty(
        'no-shadow-found',
        'the sun is at or below the ground plane: there are no sun shadows on it',
        geometry,
      );
  }
  return findPairs(analysis, geometry, groundOnly, image.clipThresholdLinear, opts);
}
