/**
 * The pair-proposal worker: `proposePairs` (src/pairs) off the page's thread. Each request brings
 * the work image as an ImageBitmap (transferred); the worker draws it onto its own OffscreenCanvas,
 * decodes the sRGB codes to linear into a buffer it keeps (resized only when the size changes),
 * proposes, maps outlines and boxes back to the frame's pixels, and sends the result with its
 * typed arrays transferred (no copy). Known planes come only when they changed (proposalMessages.ts):
 * the worker keeps the last ones and passes them, with a camera ground view, as `occludersWorld`.
 */
import { CLIP_THRESHOLD_LINEAR_FROM_SRGB } from '../../../src/radiometry/srgb.js';
import {
  proposePairs,
  SRGB8_QUANTISATION,
  SRGB8_TO_LINEAR,
  type GroundView,
  type AnalysisGeometry,
  type OccluderPolygon,
  type LinearImage,
  type PixelRect,
  type PairProposals,
  type ProposedRegion,
} from '../../../src/index.js';
import { largestRectInRegion } from './inscribedRect.js';
import type { ProposeReply, ProposeRequest } from './proposalMessages.js';

/** The worker's global (the app's tsconfig has the DOM's types, not the WebWorker ones). */
const worker = self as unknown as { postMessage(message: ProposeReply, transfer: Transferable[]): void };

let canvas: OffscreenCanvas | null = null;
let context: OffscreenCanvasRenderingContext2D | null = null;
let linear = new Float32Array(0);
/** The known planes last sent (world frame: the work image's scale does not touch them). */
let occluders: OccluderPolygon[] = [];
const scratch = { mask: new Uint8Array(0), heights: new Int32Array(0), stack: new Int32Array(0) };

/** The largest rectangle inside `region`, in frame pixels (analysis px × block ÷ scale), or null. */
function sampleRect(
  region: ProposedRegion,
  analysis: AnalysisGeometry,
  fx: number,
  fy: number,
): PixelRect | null {
  const { width, height, blockPx, fullWidth, fullHeight } = analysis;
  if (scratch.mask.length < width * height) scratch.mask = new Uint8Array(width * height);
  if (scratch.heights.length < width + 1) {
    scratch.heights = new Int32Array(width + 1);
    scratch.stack = new Int32Array(width + 1);
  }
  const r = largestRectInRegion(region.analysisPixelIndices, width, height, scratch);
  if (!r) return null;
  const x0 = r.x * blockPx;
  const y0 = r.y * blockPx;
  const x1 = Math.min(fullWidth, (r.x + r.w) * blockPx);
  const y1 = Math.min(fullHeight, (r.y + r.h) * blockPx);
  return { x: x0 * fx, y: y0 * fy, w: (x1 - x0) * fx, h: (y1 - y0) * fy };
}

/** The ground view in work-image pixels: the intrinsics (or the homography's rows) scaled by sx, sy. */
function scaledGroundView(view: GroundView, sx: number, sy: number): GroundView {
  if (view.kind === 'camera') {
    const k = view.intrinsics;
    return {
      ...view,
      intrinsics: {
        fx: k.fx * sx,
        fy: k.fy * sy,
        cx: k.cx * sx,
        cy: k.cy * sy,
        width: Math.round(k.width * sx),
        height: Math.round(k.height * sy),
      },
    };
  }
  const h = view.pixelFromGround;
  return { kind: 'homography', pixelFromGround: h.map((v, i) => (i < 3 ? v * sx : i < 6 ? v * sy : v)) };
}

function toFramePixels(region: ProposedRegion, fx: number, fy: number): void {
  const box = region.boundingBoxPx;
  const x1 = (box.x + box.w) * fx;
  const y1 = (box.y + box.h) * fy;
  box.x *= fx;
  box.y *= fy;
  box.w = x1 - box.x;
  box.h = y1 - box.y;
  for (const point of region.outlinePx) {
    point[0] *= fx;
    point[1] *= fy;
  }
}

function workImage(bitmap: ImageBitmap): LinearImage {
  const { width, height } = bitmap;
  if (canvas === null || canvas.width !== width || canvas.height !== height) {
    canvas = new OffscreenCanvas(width, height);
    context = canvas.getContext('2d', { alpha: false, willReadFrequently: true });
  }
  if (context === null) throw new Error('this browser gives workers no 2D OffscreenCanvas');
  context.drawImage(bitmap, 0, 0);
  const codes = context.getImageData(0, 0, width, height).data;
  if (linear.length !== width * height * 3) linear = new Float32Array(width * height * 3);
  for (let p = 0, i = 0; i < codes.length; p += 3, i += 4) {
    linear[p] = SRGB8_TO_LINEAR[codes[i]!]!;
    linear[p + 1] = SRGB8_TO_LINEAR[codes[i + 1]!]!;
    linear[p + 2] = SRGB8_TO_LINEAR[codes[i + 2]!]!;
  }
  return {
    width,
    height,
    data: linear,
    clipThresholdLinear: CLIP_THRESHOLD_LINEAR_FROM_SRGB,
    quantisation: SRGB8_QUANTISATION,
  };
}

self.onmessage = (event: MessageEvent<ProposeRequest>): void => {
  const { id, bitmap, frameWidth, frameHeight, sunDirectionWorld, groundView } = event.data;
  if (event.data.occludersWorld) occluders = event.data.occludersWorld;
  const start = performance.now();
  let reply: ProposeReply;
  const transfer: ArrayBuffer[] = [];
  try {
    const image = workImage(bitmap);
    const sx = image.width / frameWidth;
    const sy = image.height / frameHeight;
    const result: PairProposals = proposePairs({
      image,
      ...(sunDirectionWorld && { sunDirectionWorld }),
      ...(groundView && { groundView: scaledGroundView(groundView, sx, sy) }),
      // Occluders need a camera's rays (a homography has none): without one they are not used.
      ...(groundView?.kind === 'camera' && occluders.length > 0 && { occludersWorld: occluders }),
    });
    const sampleRectsPx = result.proposals.map((p) => ({
      shadow: sampleRect(p.shadow, result.analysis, 1 / sx, 1 / sy),
      lit: sampleRect(p.lit, result.analysis, 1 / sx, 1 / sy),
    }));
    for (const p of result.proposals) {
      toFramePixels(p.shadow, 1 / sx, 1 / sy);
      toFramePixels(p.lit, 1 / sx, 1 / sy);
      transfer.push(
        p.shadow.analysisPixelIndices.buffer as ArrayBuffer,
        p.lit.analysisPixelIndices.buffer as ArrayBuffer,
      );
    }
    transfer.push(result.shadowMask.buffer as ArrayBuffer);
    reply = { id, result, sampleRectsPx, error: '', workerMs: performance.now() - start };
  } catch (error) {
    transfer.length = 0;
    reply = {
      id,
      result: null,
      sampleRectsPx: [],
      error: error instanceof Error ? error.message : String(error),
      workerMs: 0,
    };
  } finally {
    bitmap.close();
  }
  // A buffer listed twice (a view shared by two arrays) cannot be transferred: list each once.
  worker.postMessage(reply, [...new Set(transfer)]);
};
