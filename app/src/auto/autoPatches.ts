/**
 * Accepted proposals as the sampler's patches, the way each mode has its tapped ones:
 * - camera mode: image patches (the measured rectangle as the outline), tracked by the GPU;
 * - playback and AR: world patches, the rectangle's corners cast through the frame's pinhole onto
 *   the ground plane (a rectangle on the image is a convex quad on a plane), projected again every
 *   frame with that frame's pose. With planes (a recording's version 3 `planes`), each world
 *   patch's V_s is their form factor over its quad (patchSkyVisibilityFromPlanes, as a tapped
 *   world patch's); AR sets V from its detected planes itself (xrMode's updateSkyVisibility).
 * Pair ids are the proposals' ('auto-N'); patch ids `auto-N-lit`, `auto-N-shadow`.
 */
import type {
  CameraIntrinsics,
  DiscShape,
  GroundPlane,
  PixelRect,
  QuadShape,
  RecordingPlane,
  Vec3,
} from '../../../src/index.js';
import { patchSkyVisibilityFromPlanes } from '../../../src/index.js';
import type { ImageSamplerPatch, WorldSamplerPatch } from '../../../src/gpu/index.js';
import type { AutoProposal } from './autoPairs.js';

function corners(rect: PixelRect): [number, number][] {
  return [
    [rect.x, rect.y],
    [rect.x + rect.w, rect.y],
    [rect.x + rect.w, rect.y + rect.h],
    [rect.x, rect.y + rect.h],
  ];
}

export function autoImagePatches(
  proposals: readonly AutoProposal[],
  imageWidth: number,
  imageHeight: number,
): ImageSamplerPatch[] {
  return proposals.flatMap((p) =>
    (['lit', 'shadow'] as const).map((label) => ({
      id: `${p.id}-${label}`,
      label,
      pair: p.id,
      pairConfidence: p.confidence,
      regionPx: corners(label === 'lit' ? p.litRectPx : p.shadowRectPx).flat(),
      imageWidth,
      imageHeight,
    })),
  );
}

/**
 * Where the ray through pixel (u, v) meets the plane, world metres, or null when it misses (parallel,
 * or the plane behind the camera). The camera looks down its −z with y up (the recording format's
 * and WebXR's view space); v grows downwards from the top-left, as in the intrinsics.
 */
export function groundPointAtPixelWorld(
  u: number,
  v: number,
  worldFromCamera: readonly number[],
  intrinsics: CameraIntrinsics,
  plane: GroundPlane,
): Vec3 | null {
  const m = worldFromCamera;
  const x = (u - intrinsics.cx) / intrinsics.fx;
  const y = -(v - intrinsics.cy) / intrinsics.fy;
  // d_world = R · (x, y, −1), R the upper 3×3 of the column-major matrix.
  const dx = m[0]! * x + m[4]! * y - m[8]!;
  const dy = m[1]! * x + m[5]! * y - m[9]!;
  const dz = m[2]! * x + m[6]! * y - m[10]!;
  const [nx, ny, nz] = plane.normal;
  const denominator = dx * nx + dy * ny + dz * nz;
  if (Math.abs(denominator) < 1e-9) return null;
  const ox = m[12]!;
  const oy = m[13]!;
  const oz = m[14]!;
  const t =
    ((plane.point[0] - ox) * nx + (plane.point[1] - oy) * ny + (plane.point[2] - oz) * nz) / denominator;
  if (!(t > 0)) return null;
  return [ox + t * dx, oy + t * dy, oz + t * dz];
}

/** A rectangle of the image as a quad on the plane, or null when a corner misses it. */
export function rectOnGround(
  rect: PixelRect,
  worldFromCamera: readonly number[],
  intrinsics: CameraIntrinsics,
  plane: GroundPlane,
): QuadShape | null {
  const points = corners(rect).map(([u, v]) =>
    groundPointAtPixelWorld(u, v, worldFromCamera, intrinsics, plane),
  );
  if (points.some((p) => p === null)) return null;
  return { type: 'quad', corners: points as [Vec3, Vec3, Vec3, Vec3] };
}

/**
 * The proposals as world patches on `plane`; a pair with a side off the ground is left out. With
 * `planes`, each patch carries its V_s from them (without, the sampler's default for its tilt).
 */
export function autoWorldPatches(
  proposals: readonly AutoProposal[],
  worldFromCamera: readonly number[],
  intrinsics: CameraIntrinsics,
  plane: GroundPlane,
  planes: readonly RecordingPlane[] = [],
): WorldSamplerPatch[] {
  const sky = (shape: QuadShape) =>
    planes.length > 0
      ? { skyVisibility: patchSkyVisibilityFromPlanes(shape, plane.normal, planes).skyVisibility }
      : {};
  return proposals.flatMap((p) => {
    const lit = rectOnGround(p.litRectPx, worldFromCamera, intrinsics, plane);
    const shadow = rectOnGround(p.shadowRectPx, worldFromCamera, intrinsics, plane);
    if (!lit || !shadow) return [];
    // The proposal's confidence weighs the pair in the fusion, as `estimate --auto` does.
    const pairConfidence = p.confidence;
    return [
      { id: `${p.id}-lit`, label: 'lit' as const, pair: p.id, pairConfidence, shape: lit, ...sky(lit) },
      {
        id: `${p.id}-shadow`,
        label: 'shadow' as const,
        pair: p.id,
        pairConfidence,
        shape: shadow,
        ...sky(shadow),
      },
    ];
  });
}

/**
 * A disc inside a quad on the ground, for AR, where patches are anchored discs like tapped ones:
 * centred on the corners' mean, its radius the least distance from there to an edge's line (the
 * quad is convex, so the disc lies inside it), the normal the plane's.
 */
export function discInQuad(quad: QuadShape, normal: Readonly<Vec3>): DiscShape {
  const c = quad.corners;
  const centre: Vec3 = [0, 1, 2].map((k) => (c[0][k]! + c[1][k]! + c[2][k]! + c[3][k]!) / 4) as Vec3;
  let radius = Infinity;
  for (let i = 0; i < 4; i++) {
    const a = c[i]!;
    const b = c[(i + 1) % 4]!;
    const edge = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    const toCentre = [centre[0] - a[0], centre[1] - a[1], centre[2] - a[2]];
    // |edge × toCentre| / |edge|: the distance from the centre to the edge's line.
    const cross = [
      edge[1]! * toCentre[2]! - edge[2]! * toCentre[1]!,
      edge[2]! * toCentre[0]! - edge[0]! * toCentre[2]!,
      edge[0]! * toCentre[1]! - edge[1]! * toCentre[0]!,
    ];
    radius = Math.min(
      radius,
      Math.hypot(cross[0]!, cross[1]!, cross[2]!) / Math.hypot(edge[0]!, edge[1]!, edge[2]!),
    );
  }
  return { type: 'disc', center: centre, normal: [normal[0], normal[1], normal[2]], radius_m: radius };
}
