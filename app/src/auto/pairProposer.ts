/**
 * Automatic lit/shadow pairs off the render loop. The page hands a frame (any ImageBitmapSource:
 * the playback bitmap, the camera's video, the AR camera image read back) and what it knows of
 * the view; `createImageBitmap` scales it to the work image (≤ `maxWorkSidePx` on the long side)
 * without blocking the page, and the bitmap is transferred to the worker (pairProposerWorker.ts),
 * which runs `proposePairs` and sends the proposals back with their typed arrays transferred.
 *
 * One frame at a time: `propose` while one is in flight returns null, so a slow worker never
 * queues frames. Proposing is occasional (the Auto button, a lost patch), never per frame: the
 * page's cost on frames in between is nothing.
 *
 * Known planes (AR's detected planes, a version 3 recording's `planes`) change rarely and can be
 * many (AR: up to 256 polygons of 64 points): the worker keeps the last set it was sent, and a
 * request carries them only when the mode's array is another object than the one last sent.
 */
import { occluderPolygonProblem } from '../../../src/geometry/planeSkyVisibility.js';
import type {
  GroundView,
  OccluderPolygon,
  PairProposals,
  PixelRect,
  RecordingPlane,
  Vec3,
} from '../../../src/index.js';
import type { ProposeReply, ProposeRequest } from './proposalMessages.js';

export interface PairProposerOptions {
  /**
   * Long side of the work image, pixels. proposePairs box-filters it further, in linear light, to
   * its ≤ 320 px analysis image; 640 leaves that a 2× linear average, and keeps the copy and the
   * decode in the worker to a few milliseconds whatever the camera's resolution.
   */
  maxWorkSidePx: number;
}

export const DEFAULT_PAIR_PROPOSER_OPTIONS: Readonly<PairProposerOptions> = Object.freeze({
  maxWorkSidePx: 640,
});

export type ProposalOutcome =
  | {
      ok: true;
      result: PairProposals;
      /** Per proposal: the rectangles to measure on, frame pixels (proposalMessages.ts). */
      sampleRectsPx: { shadow: PixelRect | null; lit: PixelRect | null }[];
      workerMs: number;
      totalMs: number;
    }
  | { ok: false; error: string };

export interface ProposalContext {
  sunDirectionWorld?: Vec3 | null;
  /** The camera's view of the ground, in the frame's pixels. */
  groundView?: GroundView | null;
  /** Known planar surfaces, world frame; the same array while unchanged (autoPairs.ts `AutoFrame`). */
  planesWorld?: readonly RecordingPlane[] | null;
}

/**
 * The planes as proposePairs' occluders. A polygon the sky-visibility code would skip (too few
 * points, not finite, no area, not planar: occluderPolygonProblem) is left out here too, so one bad
 * plane of a recording costs that plane, not the proposal (proposePairs refuses malformed input).
 */
export function occludersFromPlanes(planes: readonly RecordingPlane[]): OccluderPolygon[] {
  const out: OccluderPolygon[] = [];
  for (const p of planes)
    if (occluderPolygonProblem(p.polygon) === null) out.push({ id: p.id, pointsWorld: p.polygon });
  return out;
}

export class PairProposer {
  readonly options: PairProposerOptions;
  private readonly worker: Worker;
  private waiting: { id: number; resolve: (outcome: ProposalOutcome) => void; startMs: number } | null = null;
  private nextId = 0;
  private disposed = false;
  private broken = '';
  /** The planes array the worker last received (null: none yet, the worker has no occluders). */
  private sentPlanes: readonly RecordingPlane[] | null = null;

  constructor(options: Partial<PairProposerOptions> = {}) {
    this.options = { ...DEFAULT_PAIR_PROPOSER_OPTIONS, ...options };
    this.worker = new Worker(new URL('./pairProposerWorker.ts', import.meta.url), { type: 'module' });
    this.worker.onmessage = (event: MessageEvent<ProposeReply>) => {
      const { id, result, sampleRectsPx, error, workerMs } = event.data;
      const waiting = this.waiting;
      if (!waiting || waiting.id !== id) return;
      this.settle(
        result
          ? { ok: true, result, sampleRectsPx, workerMs, totalMs: performance.now() - waiting.startMs }
          : { ok: false, error: `the proposal failed (${error})` },
      );
    };
    this.worker.onerror = (event) => {
      event.preventDefault();
      this.broken = `the pair-proposal worker failed (${event.message || 'no message'})`;
      this.settle({ ok: false, error: this.broken });
    };
  }

  /** A frame is being proposed on. */
  get busy(): boolean {
    return this.waiting !== null;
  }

  /**
   * Proposes pairs on `source` (`frameWidth` × `frameHeight` pixels: outlines come back in those).
   * Null while another frame is in flight; else a promise that never rejects.
   */
  propose(
    source: ImageBitmapSource,
    frameWidth: number,
    frameHeight: number,
    context: ProposalContext = {},
  ): Promise<ProposalOutcome> | null {
    if (this.disposed || this.waiting !== null) return null;
    if (this.broken !== '') return Promise.resolve({ ok: false, error: this.broken });
    const id = this.nextId++;
    const startMs = performance.now();
    const done = new Promise<ProposalOutcome>((resolve) => (this.waiting = { id, resolve, startMs }));
    const scale = Math.min(1, this.options.maxWorkSidePx / Math.max(frameWidth, frameHeight));
    const resizeWidth = Math.max(1, Math.round(frameWidth * scale));
    const resizeHeight = Math.max(1, Math.round(frameHeight * scale));
    createImageBitmap(source, { resizeWidth, resizeHeight, resizeQuality: 'medium' }).then(
      (bitmap) => {
        if (this.disposed || this.waiting?.id !== id) {
          bitmap.close();
          return;
        }
        const request: ProposeRequest = {
          id,
          bitmap,
          frameWidth,
          frameHeight,
          sunDirectionWorld: context.sunDirectionWorld ?? null,
          groundView: context.groundView ?? null,
        };
        const planes = context.planesWorld ?? null;
        if (planes !== this.sentPlanes) {
          request.occludersWorld = planes ? occludersFromPlanes(planes) : [];
          this.sentPlanes = planes;
        }
        this.worker.postMessage(request, [bitmap]);
      },
      (error: unknown) =>
        this.settle({ ok: false, error: `the frame could not be copied (${String(error)})` }),
    );
    return done;
  }

  private settle(outcome: ProposalOutcome): void {
    const waiting = this.waiting;
    if (!waiting) return;
    this.waiting = null;
    waiting.resolve(outcome);
  }

  /** Ends the worker; a proposal in flight resolves as failed. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.worker.terminate();
    this.settle({ ok: false, error: 'the proposer was closed' });
  }
}
