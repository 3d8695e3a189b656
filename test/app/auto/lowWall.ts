/**
 * The low wall the Auto-with-planes tests (autoXrPlanes.test.ts, autoPlaybackPlanes.test.ts) tell
 * the app about, and what the sample's first frame sees of it, from the geometry alone: a pixel
 * sees the wall when its ray from the camera (the frame's pose and intrinsics, pinhole, looking down
 * −z) meets the wall's rectangle before the ground plane y = 0 — a ray–rectangle test written here,
 * independent of lumbra's groundMask.
 *
 * The wall: 0.4 m high, across the view at z = −3.5 m, 1.75 m in front of the camera. The picture
 * has no wall there (it shows the courtyard's paving): it is a known surface that hides the ground
 * behind it, placed where the proposals fall without planes (`plainProposalsOnWall`), which is
 * what makes the tests' checks able to fail.
 */
import {
  frameSunDirectionWorld,
  proposePairs,
  regionFullResolutionIndices,
  type Vec3,
} from '../../../src/index.js';
import { expect } from 'vitest';
import { readFrameImage, readRecording } from '../../../src/node/recordingFiles.js';
import { SAMPLE_DIR, sampleManifest } from '../appHarness.js';

export const WALL = { atZ: -3.5, x0: -6, x1: 6, heightM: 0.4 };
/** The wall as a recording's plane (version 3 `planes`). */
export const WALL_POLYGON: Vec3[] = [
  [WALL.x0, 0, WALL.atZ],
  [WALL.x1, 0, WALL.atZ],
  [WALL.x1, WALL.heightM, WALL.atZ],
  [WALL.x0, WALL.heightM, WALL.atZ],
];

const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
const m = frame0.camera.world_from_camera;
const k = frame0.camera.intrinsics;
/** The first frame's camera centre, world metres. */
export const EYE = [m[12]!, m[13]!, m[14]!] as const;

/** Where the segment or ray EYE + t·d meets the wall's rectangle (its t > 0), or null. */
export function wallHit(d: readonly number[]): number | null {
  if (d[2] === 0) return null;
  const t = (WALL.atZ - EYE[2]) / d[2]!;
  if (!(t > 0)) return null;
  const x = EYE[0] + t * d[0]!;
  const y = EYE[1] + t * d[1]!;
  return x > WALL.x0 && x < WALL.x1 && y > 0 && y < WALL.heightM ? t : null;
}

/** What the centre of the first frame's pixel (u, v) sees. */
export function pixelSees(u: number, v: number): 'wall' | 'ground' | 'sky' {
  const c = [(u + 0.5 - k.cx) / k.fx, -(v + 0.5 - k.cy) / k.fy, -1];
  const d = [0, 1, 2].map((r) => m[r]! * c[0]! + m[4 + r]! * c[1]! + m[8 + r]! * c[2]!);
  const tGround = d[1]! < 0 ? -EYE[1] / d[1]! : Infinity;
  const tWall = wallHit(d);
  if (tWall !== null && tWall < tGround) return 'wall';
  return tGround < Infinity ? 'ground' : 'sky';
}

/** What the pixels of rectangles (frame pixels) see, counted. */
export function rectanglesSee(
  rects: readonly { x: number; y: number; w: number; h: number }[],
): Record<'wall' | 'ground' | 'sky', number> {
  const seen = { wall: 0, ground: 0, sky: 0 };
  for (const r of rects)
    for (let v = Math.floor(r.y); v < Math.ceil(r.y + r.h); v++)
      for (let u = Math.floor(r.x); u < Math.ceil(r.x + r.w); u++) seen[pixelSees(u, v)]++;
  return seen;
}

/** What the page's `window.lumbra.auto` offers, as much of it as the wall checks read. */
export interface AutoOffer {
  state: string;
  reason: string;
  proposals: {
    id: string;
    shadowRectPx: { x: number; y: number; w: number; h: number };
    litRectPx: { x: number; y: number; w: number; h: number };
  }[];
}

/**
 * The checks both tests make of an offer on the first frame: offered, every measured rectangle
 * non-empty, and none of their pixels on the wall or the sky (some on the ground).
 */
export function expectOfferOffTheWall(offered: AutoOffer, label: string): void {
  console.log(`${label}: ${offered.reason}`);
  expect(offered.state, offered.reason).toBe('offered');
  for (const p of offered.proposals)
    for (const r of [p.shadowRectPx, p.litRectPx]) expect(r.w * r.h, p.id).toBeGreaterThan(0);
  const seen = rectanglesSee(offered.proposals.flatMap((p) => [p.shadowRectPx, p.litRectPx]));
  console.log(
    `${label}: the measured rectangles' pixels see the ground ${seen.ground}, the wall ${seen.wall}, the sky ${seen.sky}`,
  );
  expect(seen.wall).toBe(0);
  expect(seen.sky).toBe(0);
  expect(seen.ground).toBeGreaterThan(0);
}

/** Without planes, how many of the core's proposed pixels on the first frame see the wall. */
export async function plainProposalsOnWall(): Promise<{ status: string; onWall: number }> {
  const image = await readFrameImage(readRecording(SAMPLE_DIR), 0);
  const plain = proposePairs({
    image,
    sunDirectionWorld: frameSunDirectionWorld(manifest, frame0, [0, 0, 0]),
    groundView: { kind: 'camera', worldFromCamera: m, intrinsics: k, plane: manifest.ground_plane },
  });
  let onWall = 0;
  for (const p of plain.proposals)
    for (const region of [p.shadow, p.lit])
      for (const i of regionFullResolutionIndices(region, plain.analysis))
        if (pixelSees(i % k.width, Math.floor(i / k.width)) === 'wall') onWall++;
  return { status: plain.status, onWall };
}
