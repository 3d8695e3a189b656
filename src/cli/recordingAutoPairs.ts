/**
 * `lumbra estimate --recording DIR --auto`: automatic pairs per frame. Every frame is proposed
 * afresh (src/pairs), with what the recording knows of it: its camera (pose and intrinsics) and
 * the recording's ground plane as the ground's view, and the frame's sun. Proposing again each
 * frame, rather than following the first frame's regions with the poses, keeps no state between
 * frames — a frame that cannot be read or a region that leaves the view costs that frame only —
 * and the temporal filter smooths what changes from one frame's proposals to the next.
 *
 * Planes (the manifest's version 3 `planes`, or --planes) also tell which pixels see a wall, a
 * box or a bank rather than the ground: those are not proposed (proposePairs' occludersWorld).
 *
 * Sky visibility: with planes (the manifest's version 3 `planes`, or --planes), each proposed
 * region's V_s is the planes' form factor averaged over the ground its pixels see
 * (src/pairs/regionSkyVisibility.ts, the function tapped patches use); without them, or with
 * --sky-visibility-from tilt, the ground plane's unoccluded sky. Automatic regions carry no V of
 * their own, so `recording` (the default) falls through to the planes as a patch without one does.
 */
import type { PairInput } from '../estimate/pairAssessment.js';
import type { Vec3 } from '../math/vec3.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import type { RecordingFrame, RecordingManifest } from '../recording/manifest.js';
import type { SkyVisibilitySource } from '../recording/patchSkyVisibility.js';
import {
  proposalPairInput,
  proposalsTextureVariances,
  proposePairs,
  regionSkyVisibility,
  type GroundView,
  type PairProposals,
  type RegionSkyVisibility,
} from '../index.js';

/** The CSV columns --auto adds: the proposals' status, how many pairs, the best one's confidence. */
export const AUTO_COLUMNS = ['auto_status', 'auto_pairs', 'auto_confidence'] as const;

export function autoColumns(result: PairProposals | null): (string | number)[] {
  if (!result) return ['', '', ''];
  return [result.status, result.proposals.length, result.proposals[0]?.confidence ?? ''];
}

export interface AutoFramePairs {
  result: PairProposals;
  pairs: PairInput[];
  /** Per proposal (as `pairs`), the V_s given to its lit and shadow region. */
  skyVisibility: { lit: RegionSkyVisibility; shadow: RegionSkyVisibility }[];
  unavailable: string[];
}

export function autoFramePairs(
  image: LinearImage,
  manifest: RecordingManifest,
  frame: RecordingFrame,
  sunDirectionWorld: Readonly<Vec3>,
  skyVisibilityFrom: SkyVisibilitySource = 'recording',
): AutoFramePairs {
  const plane = manifest.ground_plane;
  const groundView: Extract<GroundView, { kind: 'camera' }> = {
    kind: 'camera',
    worldFromCamera: frame.camera.world_from_camera,
    intrinsics: frame.camera.intrinsics,
    plane,
  };
  // The planes are surfaces as well as occluders: the pixels that see one of them before the
  // ground are not proposed, whichever source of V is asked for.
  const planes = (manifest.planes ?? []).map((p) => ({ id: p.id, pointsWorld: p.polygon }));
  const result = proposePairs({
    image,
    sunDirectionWorld,
    groundView,
    ...(planes.length > 0 && { occludersWorld: planes }),
  });
  const polygons = skyVisibilityFrom === 'tilt' ? [] : planes;
  const skyVisibility = result.proposals.map((p) => ({
    lit: regionSkyVisibility(p.lit, result.analysis, groundView, polygons),
    shadow: regionSkyVisibility(p.shadow, result.analysis, groundView, polygons),
  }));
  // The proposals lie on the recording's ground plane: their lit side faces its normal. The
  // texture's scaling is measured over all of the frame's proposals at once.
  const texture = proposalsTextureVariances(result, image);
  const pairs = result.proposals.map((p, i) =>
    proposalPairInput(p, image, result.analysis, {
      normalWorld: plane.normal,
      skyVisibilityLit: skyVisibility[i]!.lit.skyVisibility,
      skyVisibilityShadow: skyVisibility[i]!.shadow.skyVisibility,
      textureVariance: texture[i],
    }),
  );
  const unavailable =
    result.status === 'ok' ? [] : [`no automatic pair (${result.status}): ${result.reason}`];
  return { result, pairs, skyVisibility, unavailable };
}
