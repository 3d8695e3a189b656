/**
 * The messages between the page and the pair-proposal worker (pairProposerWorker.ts). Pixel
 * coordinates in replies are the frame's own (the page's, full resolution), not the work image's:
 * the worker maps them back, so the page uses them as it would a tap's outline.
 */
import type { GroundView, OccluderPolygon, PairProposals, PixelRect, Vec3 } from '../../../src/index.js';

export interface ProposeRequest {
  id: number;
  /** The work image: the frame scaled down to at most `maxWorkSidePx` on its long side. */
  bitmap: ImageBitmap;
  /** The frame's own size, pixels: outlines come back in these pixels. */
  frameWidth: number;
  frameHeight: number;
  /** ŝ, world frame, or null when the sun is not known. */
  sunDirectionWorld: Vec3 | null;
  /** How the camera sees the ground, in the frame's pixels, or null. */
  groundView: GroundView | null;
  /**
   * The known planar surfaces (proposePairs' `occludersWorld`), sent only when they changed since
   * the last request the worker received ([] when they went away); absent: the worker keeps the
   * ones it has. They are used with a camera ground view only.
   */
  occludersWorld?: OccluderPolygon[];
}

export interface ProposeReply {
  id: number;
  /** The proposals with outlines and boxes in the frame's pixels; the masks at the analysis size. */
  result: PairProposals | null;
  /**
   * Per proposal (same order), the rectangle to measure each side on, frame pixels: the largest
   * one wholly inside the region (inscribedRect.ts), null for a region with no pixel.
   */
  sampleRectsPx: { shadow: PixelRect | null; lit: PixelRect | null }[];
  /** Why there is no result (the worker failed on this frame), '' when there is one. */
  error: string;
  /** Time the worker spent on this frame (decode + proposePairs), ms. */
  workerMs: number;
}
