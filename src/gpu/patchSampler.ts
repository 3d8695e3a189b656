/**
 * PatchSampler: per frame, the statistics of every patch (the CPU's `patchStatistics`, on the
 * GPU) and the frame's mean luminance, read back asynchronously.
 *
 *   const sampler = new PatchSampler(gl);
 *   sampler.setPatches([{ id: 'lit', label: 'lit', pair: 'a', shape }, …]);
 *   // every frame:
 *   sampler.submit(frame);                 // returns at once
 *   const result = sampler.poll();         // newest finished result, ≤ 2 frames old, or null
 *
 * Per frame the CPU projects each patch (src/geometry/patchFootprint.ts: visibility known at once), fills one
 * small parameter texture and issues the passes (samplerGpu.ts), which leave the frame's results
 * in one row of a two-row texture. Every second submit reads both rows into a pixel buffer with
 * one `readPixels` and a fence (`framesPerReadback`: in Chromium each read-back costs ~0.2 ms of
 * main thread, so two frames share one); `poll` copies out the results whose fences have passed.
 * A result is at most `maxLatencyFrames` submits old: one due and still unfinished is read with a
 * wait. A frame left alone (no second submit) is read back by the next poll that follows no
 * submit. Nothing is allocated per frame but the fence WebGL requires.
 *
 * Pacing: a caller who submits only while `wantsFrame` is true (DaylightPipeline does) never
 * waits for the GPU: when the GPU is behind, frames are left out instead of queued.
 *
 * Context loss: the sampler listens on its canvas, stops (submit returns −1), and on restore
 * rebuilds every GPU resource and retakes its templates — no reload. On a context that three.js
 * also renders with, call `renderer.resetState()` after `submit`: the sampler leaves its own
 * bindings behind.
 */
import { DEFAULT_ROBUST_CLIP_SIGMAS } from '../radiometry/patchStatistics.js';
import { CLIP_THRESHOLD_ENCODED, CLIP_THRESHOLD_LINEAR_FROM_SRGB } from '../radiometry/srgb.js';
import {
  DEFAULT_DISC_VERTEX_COUNT,
  DEFAULT_MIN_PIXEL_COUNT,
  DEFAULT_NEAR_PLANE_M,
} from '../recording/projection.js';
import {
  ATLAS_WIDTH,
  BLOCK_HEIGHT,
  MAX_PATCHES,
  PACK_TEXELS_PER_PATCH,
  PARAM_ANCHOR,
  PARAM_BOX,
  PARAM_FRAME,
  PARAM_LAYOUT,
  PARAM_SOURCE,
  PARAM_SPANS,
} from './gpuLayout.js';
import { createSampleResult, readPatchResult, setVisibility, type SampleResult } from './sampleResult.js';
import { READBACK_SLOTS, SamplerGpu, type FramePassInput } from './samplerGpu.js';
import type { SamplerFrame } from './samplerFrame.js';
import {
  preparePatches,
  type ImageSamplerPatch,
  type PreparedPatch,
  type SamplerPatch,
} from './samplerPatch.js';
import { TemplateTracker } from './templateTracker.js';
import { TypedEventEmitter, type TypedEvent } from './typedEvents.js';

export interface PatchSamplerOptions {
  /** Fewer pixels than this is no measurement (`too-few-pixels`). */
  minPixelCount: number;
  /** Near clipping plane, metres in front of the camera. */
  nearPlaneM: number;
  /** Vertices of the polygon standing in for a disc. */
  discVertexCount: number;
  /** Inliers lie within this many robust σ of the median luminance (patchStatistics.ts). */
  robustClipSigmas: number;
  /**
   * A result is delivered at most this many submits after its own (1–4; default 2). It is also
   * the pacing limit (`wantsFrame`): more keeps a slow GPU busier (frames queue behind the ones
   * in flight) at the price of later results.
   */
  maxLatencyFrames: number;
  /** Frames that share one read-back: 2 (default; needs maxLatencyFrames ≥ 2) or 1. */
  framesPerReadback: number;
  /** Camera mode: below this ZNCC the template counts as lost. */
  minTrackingScore: number;
}

export const DEFAULT_PATCH_SAMPLER_OPTIONS: Readonly<PatchSamplerOptions> = Object.freeze({
  minPixelCount: DEFAULT_MIN_PIXEL_COUNT,
  nearPlaneM: DEFAULT_NEAR_PLANE_M,
  discVertexCount: DEFAULT_DISC_VERTEX_COUNT,
  robustClipSigmas: DEFAULT_ROBUST_CLIP_SIGMAS,
  maxLatencyFrames: 2,
  framesPerReadback: 2,
  // 0.8: a true match scores ~1 (ZNCC ignores gain and offset: a cloud does not lose it); on a
  // smooth texture (6 px blobs) unrelated 16×16 windows reached 0.67 in test/gpu/tracking.test.ts.
  minTrackingScore: 0.8,
});

export type SamplerEventMap = {
  contextlost: TypedEvent<'contextlost'>;
  contextrestored: TypedEvent<'contextrestored'>;
};

/**
 * Result objects in turn: a frame's stays valid for this many submits. More than the largest
 * maxLatencyFrames (4) plus one, so that a submit never overwrites a result that is not due yet.
 */
const FRAME_RECORDS = 6;

interface FrameRecord {
  frame: number;
  /** free: delivered (or never used); waiting: submitted, read-back not yet issued; issued. */
  state: 'free' | 'waiting' | 'issued';
  result: SampleResult;
}

interface Readback {
  busy: boolean;
  firstFrame: number;
  frameCount: number;
  /** Texels per row read. */
  width: number;
}

export class PatchSampler extends TypedEventEmitter<SamplerEventMap> {
  readonly gl: WebGL2RenderingContext;
  readonly options: Readonly<PatchSamplerOptions>;
  private gpu: SamplerGpu | null;
  private tracker: TemplateTracker | null = null;
  private prepared: PreparedPatch[] = [];
  private records: FrameRecord[] = [];
  private readonly readbacks: Readback[] = Array.from({ length: READBACK_SLOTS }, () => ({
    busy: false,
    firstFrame: -1,
    frameCount: 0,
    width: 0,
  }));
  private readbacksIssued = 0;
  private pollsSinceSubmit = 0;
  private submitted = 0;
  private lost = false;
  private disposed = false;
  /** Results overwritten before anyone polled them. */
  droppedResults = 0;
  /** Results that were read with a wait (fence unsignalled when due). */
  waitedResults = 0;
  private readonly captureCentres = new Float32Array(2 * MAX_PATCHES);
  private readonly passInput: FramePassInput = {
    frameTexture: null as unknown as WebGLTexture,
    patchCount: 0,
    atlasRowsUsed: 0,
    frameWidth: 1,
    frameHeight: 1,
    paramTexels: 0,
    trackState: null,
  };
  private readonly lastCentres = new Float32Array(2 * MAX_PATCHES);
  private readonly lostEvent: TypedEvent<'contextlost'> = { type: 'contextlost' };
  private readonly restoredEvent: TypedEvent<'contextrestored'> = { type: 'contextrestored' };
  private readonly canvas: HTMLCanvasElement | OffscreenCanvas;

  constructor(gl: WebGL2RenderingContext, options: Partial<PatchSamplerOptions> = {}) {
    super();
    const o = { ...DEFAULT_PATCH_SAMPLER_OPTIONS, ...options };
    if (!Number.isInteger(o.minPixelCount) || o.minPixelCount < 1)
      throw new RangeError(`minPixelCount must be a positive integer, got ${o.minPixelCount}`);
    if (!(o.nearPlaneM > 0)) throw new RangeError(`nearPlaneM must be positive, got ${o.nearPlaneM}`);
    if (!(o.robustClipSigmas > 0))
      throw new RangeError(`robustClipSigmas must be positive, got ${o.robustClipSigmas}`);
    if (!Number.isInteger(o.maxLatencyFrames) || o.maxLatencyFrames < 1 || o.maxLatencyFrames > 4)
      throw new RangeError(`maxLatencyFrames must be 1, 2, 3 or 4, got ${o.maxLatencyFrames}`);
    if (o.framesPerReadback !== 1 && o.framesPerReadback !== 2)
      throw new RangeError(`framesPerReadback must be 1 or 2, got ${o.framesPerReadback}`);
    if (o.framesPerReadback > o.maxLatencyFrames)
      throw new RangeError('framesPerReadback 2 needs maxLatencyFrames 2 or more');
    if (!(o.minTrackingScore > -1 && o.minTrackingScore <= 1))
      throw new RangeError(`minTrackingScore must be in (−1, 1], got ${o.minTrackingScore}`);
    this.options = Object.freeze(o);
    this.gl = gl;
    this.gpu = new SamplerGpu(gl, o.robustClipSigmas);
    this.canvas = gl.canvas;
    this.canvas.addEventListener('webglcontextlost', this.onContextLost as EventListener);
    this.canvas.addEventListener('webglcontextrestored', this.onContextRestored as EventListener);
    this.setPatches([]);
  }

  /** False while the context is lost (and after dispose). */
  get isReady(): boolean {
    return !this.lost && !this.disposed;
  }

  /** Frames submitted so far. */
  get submittedFrames(): number {
    return this.submitted;
  }

  /** Submitted frames whose results have not been delivered (nor overwritten) yet. */
  get framesInFlight(): number {
    let n = 0;
    for (let i = 0; i < this.records.length; i++) if (this.records[i]!.state !== 'free') n++;
    return n;
  }

  /**
   * Pacing: whether a frame submitted now keeps fewer than `maxLatencyFrames` frames in flight
   * before it (false while the context is lost). A result is due `maxLatencyFrames` submits after
   * its own, so a caller who submits only when this is true never makes a result due before its
   * fence has passed: it never waits for the GPU (`waitedResults` stays 0), never queues more
   * GPU work than that, and never loses a result. Ask after `poll`: what it delivered is no
   * longer in flight.
   */
  get wantsFrame(): boolean {
    return this.isReady && this.gpu !== null && this.framesInFlight < this.options.maxLatencyFrames;
  }

  /** @internal The prepared patches, for the pipeline that drives this sampler. */
  get patches(): readonly PreparedPatch[] {
    return this.prepared;
  }

  /**
   * Moves world patch `index` by `offsetWorld` metres from the shape it was given, from the next
   * submit on (WebXR: its anchor moved). The pairs, the filter's history and the results' layout
   * stay; nothing is allocated, so it may be called every frame.
   */
  setWorldPatchOffset(index: number, offsetWorld: Readonly<ArrayLike<number>>): void {
    this.checkLive();
    const prepared = this.prepared[index];
    if (!prepared)
      throw new RangeError(
        `setWorldPatchOffset: there is no patch ${index} (${this.prepared.length} patches)`,
      );
    if (!prepared.isWorld)
      throw new RangeError(`setWorldPatchOffset: patch "${prepared.source.id}" is an image patch`);
    prepared.footprint.setWorldOffset(offsetWorld[0]!, offsetWorld[1]!, offsetWorld[2]!);
  }

  /**
   * Sets patch `index`'s sky visibility V_s (e.g. computed from detected planes when they change,
   * src/geometry/planeSkyVisibility.ts) for the results from the next read-back on. The pairs, the
   * filter's history and the results' layout stay; nothing is allocated.
   */
  setPatchSkyVisibility(index: number, skyVisibility: number): void {
    this.checkLive();
    const prepared = this.prepared[index];
    if (!prepared)
      throw new RangeError(
        `setPatchSkyVisibility: there is no patch ${index} (${this.prepared.length} patches)`,
      );
    if (!(skyVisibility >= 0 && skyVisibility <= 1))
      throw new RangeError(`setPatchSkyVisibility: ${skyVisibility} is not in [0, 1]`);
    prepared.skyVisibility = skyVisibility;
    for (const record of this.records) record.result.patches[index]!.skyVisibility = skyVisibility;
  }

  /**
   * Replaces the patches (≤ 16). Image patches are tracked from the next submitted frame on, which
   * must show them where they were drawn. Allocates: call when the patches change.
   */
  setPatches(patches: readonly SamplerPatch[]): void {
    this.checkLive();
    const prepared = preparePatches(patches, this.options.minPixelCount, this.options.discVertexCount);
    this.prepared = prepared;
    // Results of the old patches are no longer meaningful.
    this.records = Array.from({ length: FRAME_RECORDS }, () => ({
      frame: -1,
      state: 'free' as const,
      result: createSampleResult(prepared),
    }));
    for (const r of this.readbacks) r.busy = false;
    prepared.forEach((p, i) => {
      this.lastCentres[2 * i] = p.anchorPx[0];
      this.lastCentres[2 * i + 1] = p.anchorPx[1];
      if (p.tracked) this.requestCapture(i, p.anchorPx[0], p.anchorPx[1]);
    });
  }

  /**
   * Measures `frame` (GPU work is queued; returns at once). Returns the frame's number, or −1
   * while the context is lost.
   */
  submit(frame: SamplerFrame): number {
    this.checkLive();
    const gpu = this.gpu;
    if (this.lost || gpu === null || this.gl.isContextLost()) return -1;
    const { width, height } = frame;
    if (frame.texture === null) throw new RangeError('submit: the frame has no texture');
    if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0)
      throw new RangeError(`submit: frame size ${width}×${height} is not positive integers`);
    const frameNumber = this.submitted;
    const record = this.records[frameNumber % FRAME_RECORDS]!;
    if (record.state !== 'free') {
      // Nobody polled for four frames: this result is overwritten (its read-back skips it).
      this.droppedResults++;
      record.state = 'free';
    }
    const result = record.result;
    // CPU: footprints and the atlas layout (visibility of world patches is known here).
    let rows = 0;
    let spanTexels = 0;
    let tracked = false;
    const maxRows = gpu.maxAtlasRows;
    for (let p = 0; p < this.prepared.length; p++) {
      const prepared = this.prepared[p]!;
      const fp = prepared.footprint;
      const patchResult = result.patches[p]!;
      if (prepared.isWorld) {
        if (frame.camera === null)
          throw new RangeError(
            `submit: patch "${prepared.source.id}" is in world coordinates and needs the frame's camera`,
          );
        setVisibility(
          patchResult,
          fp.project(frame.camera, this.options.minPixelCount, this.options.nearPlaneM),
        );
      } else {
        const source = prepared.source as ImageSamplerPatch;
        if (source.imageWidth !== width || source.imageHeight !== height) {
          throw new RangeError(
            `submit: patch "${source.id}" was drawn on a ${source.imageWidth}×${source.imageHeight} image, the frame is ${width}×${height}`,
          );
        }
        setVisibility(patchResult, fp.status);
        tracked ||= prepared.tracked;
      }
      const patchRows =
        fp.pixelCount > 0 ? roundUp(Math.ceil((fp.boxWidth * fp.boxHeight) / ATLAS_WIDTH), BLOCK_HEIGHT) : 0;
      if (rows + patchRows > maxRows) {
        setVisibility(patchResult, 'too-many-pixels');
        continue;
      }
      rows += patchRows;
      spanTexels += fp.boxHeight;
    }
    gpu.ensureCapacity(rows, PARAM_SPANS + spanTexels, width, height);
    this.tracker?.ensureFrameSize(width, height);
    this.writeParams(gpu.paramData, frame, result);
    const input = this.passInput;
    input.frameTexture = frame.texture;
    input.patchCount = this.prepared.length;
    input.atlasRowsUsed = rows;
    input.frameWidth = width;
    input.frameHeight = height;
    input.paramTexels = PARAM_SPANS + spanTexels;
    input.trackState = null;
    gpu.beginFrame(input);
    if (tracked && this.tracker !== null) {
      this.tracker.run(this.prepared.length, width, height, this.captureCentres);
      input.trackState = this.tracker.stateTexture;
    }
    gpu.runFrame(input, frameNumber & 1);
    record.frame = frameNumber;
    record.state = 'waiting';
    result.frame = frameNumber;
    result.timeUtcMs = frame.timeUtcMs;
    result.tag = frame.tag;
    this.submitted++;
    this.pollsSinceSubmit = 0;
    const previous = this.records[(frameNumber + FRAME_RECORDS - 1) % FRAME_RECORDS]!;
    if (this.options.framesPerReadback === 1 || (frameNumber & 1) === 0) {
      if (this.options.framesPerReadback === 1) this.issueReadback(frameNumber, 1);
    } else if (previous.state === 'waiting' && previous.frame === frameNumber - 1) {
      this.issueReadback(frameNumber - 1, 2);
    } else {
      this.issueReadback(frameNumber, 1);
    }
    return frameNumber;
  }

  /**
   * Delivers the results whose read-back has finished, oldest first, to `onResult` (if given),
   * and returns the newest (null if none finished since the last poll). A result that is
   * `maxLatencyFrames` old is read even if unfinished (the driver waits). Call once a frame.
   */
  poll(onResult?: (result: SampleResult) => void): SampleResult | null {
    const gpu = this.gpu;
    if (this.lost || this.disposed || gpu === null) return null;
    // A frame still waiting for its partner, and a poll without a submit since: read it alone.
    if (++this.pollsSinceSubmit >= 2 && this.submitted > 0) {
      const last = this.records[(this.submitted - 1) % FRAME_RECORDS]!;
      if (last.state === 'waiting' && last.frame === this.submitted - 1) this.issueReadback(last.frame, 1);
    }
    let newest: SampleResult | null = null;
    for (;;) {
      let oldest = -1;
      for (let i = 0; i < this.readbacks.length; i++) {
        const r = this.readbacks[i]!;
        if (r.busy && (oldest < 0 || r.firstFrame < this.readbacks[oldest]!.firstFrame)) oldest = i;
      }
      if (oldest < 0) break;
      const readback = this.readbacks[oldest]!;
      const age = this.submitted - 1 - readback.firstFrame;
      const ready = gpu.readback.isReady(oldest);
      if (!ready && age < this.options.maxLatencyFrames) break;
      newest = this.resolve(oldest, !ready, onResult) ?? newest;
    }
    return newest;
  }

  /** Reads back `count` frames from `firstFrame` (pack rows by parity), into the next slot. */
  private issueReadback(firstFrame: number, count: number): void {
    const gpu = this.gpu!;
    const index = this.readbacksIssued % READBACK_SLOTS;
    // Only if nobody polled for several frames: the slot is still in use; empty it first.
    if (this.readbacks[index]!.busy) this.resolve(index, true, undefined);
    const readback = this.readbacks[index]!;
    readback.busy = true;
    readback.firstFrame = firstFrame;
    readback.frameCount = count;
    readback.width = 1 + PACK_TEXELS_PER_PATCH * this.prepared.length;
    gpu.issueReadback(index, this.prepared.length, firstFrame & 1, count);
    for (let i = 0; i < count; i++) {
      const record = this.records[(firstFrame + i) % FRAME_RECORDS]!;
      if (record.frame === firstFrame + i) record.state = 'issued';
    }
    this.readbacksIssued++;
  }

  /** Frees every GPU resource and stops listening to the canvas. Safe to call twice. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.canvas.removeEventListener('webglcontextlost', this.onContextLost as EventListener);
    this.canvas.removeEventListener('webglcontextrestored', this.onContextRestored as EventListener);
    if (!this.lost) {
      this.gpu?.dispose();
      this.tracker?.dispose();
    }
    this.gpu = null;
    this.tracker = null;
    this.removeAllListeners();
  }

  /** Copies read-back `index` out and fills its frames' results; returns the newest delivered. */
  private resolve(
    index: number,
    waited: boolean,
    onResult: ((result: SampleResult) => void) | undefined,
  ): SampleResult | null {
    const readback = this.readbacks[index]!;
    readback.busy = false;
    const data = this.gpu!.readback.read(index, readback.width * readback.frameCount * 4);
    let newest: SampleResult | null = null;
    for (let i = 0; i < readback.frameCount; i++) {
      const frame = readback.firstFrame + i;
      const record = this.records[frame % FRAME_RECORDS]!;
      if (record.frame !== frame || record.state !== 'issued') continue; // overwritten meanwhile
      record.state = 'free';
      const result = record.result;
      const rowStart = i * readback.width * 4;
      result.latencyFrames = this.submitted - 1 - frame;
      result.waited = waited;
      if (waited) this.waitedResults++;
      result.frameMeanLuminance = data[rowStart]!;
      result.framePixelCount = data[rowStart + 1]!;
      const exposureChange = data[rowStart + 2]!;
      result.exposureChange = exposureChange > 0 ? exposureChange : Number.NaN;
      result.exposureAgreement = data[rowStart + 3]!;
      for (let p = 0; p < this.prepared.length; p++) {
        const prepared = this.prepared[p]!;
        const patchResult = result.patches[p]!;
        readPatchResult(
          patchResult,
          data,
          rowStart,
          p,
          prepared,
          this.options.minPixelCount,
          this.options.minTrackingScore,
        );
        if (prepared.tracked && patchResult.visibility !== 'tracking-lost') {
          this.lastCentres[2 * p] = patchResult.trackedCenterPx[0];
          this.lastCentres[2 * p + 1] = patchResult.trackedCenterPx[1];
        }
      }
      onResult?.(result);
      newest = result;
    }
    return newest;
  }

  private writeParams(data: Float32Array, frame: SamplerFrame, result: SampleResult): void {
    const linear = frame.encoding === 'linear';
    let row = 0;
    let spanBase = 0;
    for (let p = 0; p < this.prepared.length; p++) {
      const prepared = this.prepared[p]!;
      const fp = prepared.footprint;
      const usable = result.patches[p]!.visibility !== 'too-many-pixels' && fp.pixelCount > 0;
      const rows = usable ? roundUp(Math.ceil((fp.boxWidth * fp.boxHeight) / ATLAS_WIDTH), BLOCK_HEIGHT) : 0;
      set4(
        data,
        PARAM_BOX + p,
        usable ? fp.boxX : 0,
        usable ? fp.boxY : 0,
        usable ? fp.boxWidth : 0,
        usable ? fp.boxHeight : 0,
      );
      set4(data, PARAM_LAYOUT + p, row, rows, spanBase, prepared.tracked ? 1 : 0);
      set4(
        data,
        PARAM_ANCHOR + p,
        prepared.anchorPx[0],
        prepared.anchorPx[1],
        this.captureCentres[2 * p]!,
        this.captureCentres[2 * p + 1]!,
      );
      if (usable) {
        for (let r = 0; r < fp.boxHeight; r++)
          set4(data, PARAM_SPANS + spanBase + r, fp.spanFirst[r]!, fp.spanEnd[r]!, 0, 0);
        spanBase += fp.boxHeight;
      }
      row += rows;
    }
    const clip =
      frame.clipThresholdLinear ?? (linear ? CLIP_THRESHOLD_ENCODED : CLIP_THRESHOLD_LINEAR_FROM_SRGB);
    set4(data, PARAM_FRAME, frame.width, frame.height, this.prepared.length, clip);
    set4(data, PARAM_SOURCE, linear ? 1 : 0, frame.bottomUp ? 1 : 0, row, this.gpu!.atlasCapacityRows);
  }

  private requestCapture(p: number, x: number, y: number): void {
    this.captureCentres[2 * p] = x;
    this.captureCentres[2 * p + 1] = y;
    if (this.tracker === null && !this.lost && this.gpu !== null)
      this.tracker = new TemplateTracker(this.gl, this.options.minTrackingScore);
    this.tracker?.requestCapture(p);
  }

  private checkLive(): void {
    if (this.disposed) throw new Error('lumbra/gpu: PatchSampler used after dispose()');
  }

  private readonly onContextLost = (event: Event): void => {
    // Without preventDefault the browser never restores the context.
    event.preventDefault();
    if (this.lost) return;
    this.lost = true;
    // Every GL object died with the context: drop them without GL calls.
    this.gpu = null;
    this.tracker = null;
    for (const record of this.records) record.state = 'free';
    for (const readback of this.readbacks) readback.busy = false;
    this.dispatch(this.lostEvent);
  };

  private readonly onContextRestored = (): void => {
    if (!this.lost || this.disposed) return;
    this.gpu = new SamplerGpu(this.gl, this.options.robustClipSigmas);
    this.lost = false;
    // Templates are gone: take them again where the patches were last seen.
    this.prepared.forEach((p, i) => {
      if (p.tracked) this.requestCapture(i, this.lastCentres[2 * i]!, this.lastCentres[2 * i + 1]!);
    });
    this.dispatch(this.restoredEvent);
  };
}

function roundUp(value: number, multiple: number): number {
  return Math.ceil(value / multiple) * multiple;
}

function set4(data: Float32Array, texel: number, x: number, y: number, z: number, w: number): void {
  const o = 4 * texel;
  data[o] = x;
  data[o + 1] = y;
  data[o + 2] = z;
  data[o + 3] = w;
}
