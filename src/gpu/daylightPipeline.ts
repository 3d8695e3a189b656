/**
 * DaylightPipeline: frame → patch samples (GPU) → estimate → temporal filter → rig, every frame
 * or every k-th, with typed lowercase events.
 *
 *   const pipeline = new DaylightPipeline({ gl, patches, sunDirectionWorld, rig, source });
 *   pipeline.addEventListener('statuschange', (e) => console.log(e.status, e.reason));
 *   pipeline.start();            // its own requestAnimationFrame loop (or an XRSession's)
 *   // … or call pipeline.processFrame(frame) from your own loop instead.
 *   pipeline.setPatches(tapped); // a person tapped another patch (the filter starts afresh)
 *   pipeline.dispose();
 *
 * Each frame carries its UTC time (`timeUtcMs`) and a tag of the caller's (a recording frame's
 * index, a counter); both come back with the result it gave, up to two frames later, and the sun
 * is asked for by them (`sunDirectionWorld(timeUtcMs, tag)`), so a late result is paired with its
 * own frame's sun and not with the one on screen.
 *
 * A frame without a measurement (a patch off screen, behind the camera, too small, lost by the
 * tracker, clipped) gives the filter no estimate: it holds the last good value and says why, and
 * the rig keeps its light — rescaled, frame by frame, by the exposure change the sampler measures
 * from the frames themselves (`SampleResult.exposureChange`), so that when auto-exposure moves
 * while the patches are out of view the light stays in the video's units
 * (`filtered.heldExposure`: 'rescaled'; 'not-rescaled' once a change could not be measured or a
 * result was skipped; docs/live-estimation.md). The rig is reached through one method, `setDaylight` (DaylightRig's),
 * so this module has no three.js import.
 *
 * Units: the rig receives E⊥sun and E⊥sky per channel in the camera's linear units (docs/design.md).
 */
import {
  createDaylightEstimate,
  estimateDaylight,
  type DaylightEstimate,
  type EstimateInput,
} from '../estimate/estimateDaylight.js';
import {
  DaylightFilter,
  type DaylightFilterOptions,
  type DaylightFilterStatus,
  type DaylightSample,
  type FilteredDaylight,
} from '../estimate/daylightFilter.js';
import type { EstimateStatus } from '../estimate/status.js';
import type { Vec3 } from '../math/vec3.js';
import type { FrameSource } from './frameSource.js';
import { PatchSampler, type PatchSamplerOptions } from './patchSampler.js';
import { SamplePairs } from './samplePairs.js';
import type { SampleResult } from './sampleResult.js';
import type { SamplerFrame } from './samplerFrame.js';
import type { PatchVisibility, SamplerPatch } from './samplerPatch.js';
import { TypedEventEmitter, type TypedEvent } from './typedEvents.js';
import { WorkerPatchSampler } from './workerSampler.js';

/** What the pipeline drives: a `DaylightRig` (lumbra/three), or anything with its `setDaylight`. */
export interface DaylightTarget {
  setDaylight(daylight: {
    sunIrradiance: ArrayLike<number>;
    skyIrradiance: ArrayLike<number>;
    sunDirectionWorld?: ArrayLike<number>;
    hasEstimate?: boolean;
  }): unknown;
}

/** `requestAnimationFrame` of a window or of an XRSession (whose callback also gets the XRFrame). */
export interface FrameScheduler {
  requestAnimationFrame(callback: (animationTimeMs: number, xrFrame?: unknown) => void): number;
  cancelAnimationFrame(handle: number): void;
}

/** The estimator's options that the pipeline passes on (EstimateInput, src/estimate). */
export type PipelineEstimateOptions = Pick<
  EstimateInput,
  'meanAlbedo' | 'groundAlbedo' | 'whiteBalanceNormalWorld' | 'whiteBalanceSkyVisibility' | 'thresholds'
>;

export interface DaylightPipelineOptions {
  /** The context the sampler runs on (the page's); not needed with `workerSampler`. */
  gl?: WebGL2RenderingContext;
  /**
   * Sample in a worker instead (WorkerPatchSampler, its options its own; the pipeline owns and
   * disposes it): each frame handed to processFrame then carries its pixels as `frame.image` (a
   * VideoFrame or ImageBitmap, transferred; `frame.texture` unused), and the page's cost of a
   * frame is that image and one message.
   */
  workerSampler?: WorkerPatchSampler;
  /** In lit/shadow pairs; a pair with one patch so far is sampled, not estimated (samplePairs.ts). */
  patches: readonly SamplerPatch[];
  /**
   * ŝ, world frame: a fixed vector, or a function of the frame's UTC time (ms) and tag — e.g. the
   * SPA for the place at that time (src/solar), or a recording frame's sun (src/recording/frameSun.ts).
   * The returned vector is read at once (it may be reused).
   */
  sunDirectionWorld: Readonly<Vec3> | ((timeUtcMs: number, tag: number) => Readonly<Vec3>);
  /** Receives the filtered estimate each time one arrives. Optional. */
  rig?: DaylightTarget | null;
  /** Frames for `start()`'s loop. The pipeline owns it: `dispose()` disposes it. */
  source?: FrameSource | null;
  /** Where `start()` gets its animation frames. Default: the global `requestAnimationFrame`. */
  scheduler?: FrameScheduler;
  /** Sample every k-th frame (1: every frame). Results are still polled every frame. */
  sampleEveryNthFrame?: number;
  sampler?: Partial<PatchSamplerOptions>;
  filter?: Partial<DaylightFilterOptions>;
  estimate?: PipelineEstimateOptions;
  /**
   * Called after each submit. The sampler leaves its own GL state behind: when three.js renders
   * with the same context, pass `() => renderer.resetState()`.
   */
  resetState?: () => void;
}

export type PipelineStatus = 'idle' | 'running' | 'context-lost' | 'disposed';

/**
 * What `processFrame` did with its frame: `submitted` (sampled; its result comes with a later
 * call), or why not: `no-frame` (null, or no texture), `no-pair` (no pair has both patches),
 * `not-nth` (sampleEveryNthFrame), `gpu-busy` (paced: the GPU has not finished the frames in
 * flight, or a worker sampler is still starting; counted in `gpuBusyFrames`), `context-lost` (also:
 * a worker sampler that could not start, `sampler.problem` says why).
 */
export type FrameOutcome = 'submitted' | 'no-frame' | 'no-pair' | 'not-nth' | 'gpu-busy' | 'context-lost';

export interface SampleEvent extends TypedEvent<'sample'> {
  /** The sampler's result (reused by it: copy what you keep). */
  result: SampleResult;
}
export interface EstimateEvent extends TypedEvent<'estimate'> {
  /** The sampler's number of the frame the estimate came from (0, 1, 2, … submits). */
  frame: number;
  /** That frame's `tag` and `timeUtcMs`, as submitted. */
  tag: number;
  timeUtcMs: number;
  /** The sun the estimate used (the pipeline's sunDirectionWorld for that frame; reused). */
  sunDirectionWorld: Readonly<Vec3>;
  /** The sampler's result for that frame (tracked positions included); valid during the event only. */
  result: SampleResult;
  /** The estimator's output for that frame; null when no pair was measured (see `reason`). */
  estimate: DaylightEstimate | null;
  /** What the filter took: the estimate, or, with no pair measured, a no-valid-pair sample saying why. */
  sample: DaylightSample;
  /** The filtered daylight the rig received (reused: copy what you keep). */
  filtered: FilteredDaylight;
  /**
   * Why, in words: the filter's reason, and, when some pairs were measured and others were not,
   * which were left out and why (built when either changes, not every frame).
   */
  reason: string;
}
export interface StatusChangeEvent extends TypedEvent<'statuschange'> {
  status: DaylightFilterStatus;
  previousStatus: DaylightFilterStatus;
  /** The estimator's status for the frame (no-valid-pair when no pair was measured). */
  estimateStatus: EstimateStatus;
  reason: string;
}
export interface VisibilityChangeEvent extends TypedEvent<'visibilitychange'> {
  patchId: string;
  visibility: PatchVisibility;
  previousVisibility: PatchVisibility | null;
  reason: string;
}

export type DaylightPipelineEventMap = {
  sample: SampleEvent;
  estimate: EstimateEvent;
  statuschange: StatusChangeEvent;
  visibilitychange: VisibilityChangeEvent;
  contextlost: TypedEvent<'contextlost'>;
  contextrestored: TypedEvent<'contextrestored'>;
};

export class DaylightPipeline extends TypedEventEmitter<DaylightPipelineEventMap> {
  /** The sampler: on the page (PatchSampler) or in a worker (WorkerPatchSampler). */
  readonly sampler: PatchSampler | WorkerPatchSampler;
  readonly filter: DaylightFilter;
  readonly sampleEveryNthFrame: number;
  /** The estimate of the last frame that had one measured pair at least (null before; reused: copy what you keep). */
  lastEstimate: DaylightEstimate | null = null;
  /** The estimator's output, refilled for every measured frame (no allocation per frame). */
  private readonly estimateTarget: DaylightEstimate = createDaylightEstimate();
  private state: PipelineStatus = 'idle';
  private rig: DaylightTarget | null;
  private readonly source: FrameSource | null;
  private readonly scheduler: FrameScheduler | null;
  private readonly sunDirection: DaylightPipelineOptions['sunDirectionWorld'];
  private readonly resetState: (() => void) | null;
  private pairs: SamplePairs;
  private readonly estimateInput: EstimateInput;
  /** The filter's input for a frame with no measured pair. */
  private readonly noSample: DaylightSample = {
    hasEstimate: false,
    status: 'no-valid-pair',
    reason: '',
    sunIrradiance: [0, 0, 0],
    skyIrradiance: [0, 0, 0],
  };
  private readonly rigInput = {
    sunIrradiance: [0, 0, 0] as number[],
    skyIrradiance: [0, 0, 0] as number[],
    sunDirectionWorld: [0, 1, 0] as Vec3,
    hasEstimate: false,
  };
  private readonly visibility: (PatchVisibility | null)[];
  private lastFiltered: FilteredDaylight | null = null;
  /** The sampler's frame number of the last result delivered (−1: none since setPatches). */
  private lastResultFrame = -1;
  private framesSeen = 0;
  /** Set by `wantsFrame`'s poll, so that the processFrame after it does not poll twice. */
  private polled = false;
  /** Frames handed to processFrame and left out because the GPU was behind (pacing). */
  gpuBusyFrames = 0;
  private handle = -1;
  private lastFilterStatus: DaylightFilterStatus = 'waiting';
  private lastEstimateStatus: EstimateStatus | null = null;
  /** The last composed reason and what it was composed of. */
  private reasonCache = { filtered: '', leftOut: '', reason: '' };
  private readonly events = {
    sample: { type: 'sample', result: null as unknown as SampleResult } as SampleEvent,
    estimate: {
      type: 'estimate',
      frame: -1,
      tag: -1,
      timeUtcMs: 0,
      sunDirectionWorld: [0, 1, 0],
      result: null as unknown as SampleResult,
      estimate: null,
      sample: null as unknown as DaylightSample,
      filtered: null as unknown as FilteredDaylight,
      reason: '',
    } as EstimateEvent,
    statuschange: {
      type: 'statuschange',
      status: 'waiting',
      previousStatus: 'waiting',
      estimateStatus: 'no-valid-pair',
      reason: '',
    } as StatusChangeEvent,
    visibilitychange: {
      type: 'visibilitychange',
      patchId: '',
      visibility: 'off-screen',
      previousVisibility: null,
      reason: '',
    } as VisibilityChangeEvent,
    contextlost: { type: 'contextlost' } as TypedEvent<'contextlost'>,
    contextrestored: { type: 'contextrestored' } as TypedEvent<'contextrestored'>,
  };

  constructor(options: DaylightPipelineOptions) {
    super();
    const k = options.sampleEveryNthFrame ?? 1;
    if (!Number.isInteger(k) || k < 1)
      throw new RangeError(`sampleEveryNthFrame must be a positive integer, got ${k}`);
    this.sampleEveryNthFrame = k;
    if (options.workerSampler) this.sampler = options.workerSampler;
    else if (options.gl) this.sampler = new PatchSampler(options.gl, options.sampler);
    else throw new TypeError('lumbra/gpu: DaylightPipeline needs a gl context or a workerSampler');
    try {
      this.sampler.setPatches(options.patches);
      this.pairs = new SamplePairs(this.sampler.patches);
    } catch (error) {
      this.sampler.dispose();
      throw error;
    }
    this.filter = new DaylightFilter(options.filter);
    this.rig = options.rig ?? null;
    this.source = options.source ?? null;
    this.scheduler = options.scheduler ?? (typeof requestAnimationFrame === 'function' ? globalThis : null);
    this.sunDirection = options.sunDirectionWorld;
    this.resetState = options.resetState ?? null;
    this.estimateInput = {
      pairs: this.pairs.pairs,
      sunDirectionWorld: [0, 1, 0],
      frameMeanLuminance: 0,
      ...options.estimate,
    };
    this.visibility = this.sampler.patches.map(() => null);
    this.sampler.addEventListener('contextlost', this.onContextLost);
    this.sampler.addEventListener('contextrestored', this.onContextRestored);
  }

  get status(): PipelineStatus {
    return this.state;
  }

  /** The filter's output after the last result (reused by the filter), null before the first. */
  get filtered(): FilteredDaylight | null {
    return this.lastFiltered;
  }

  /**
   * Changes the estimator's options from the next result on (e.g. the ground's albedo picked by
   * the person); a key set to undefined goes back to the estimator's default. Not per frame.
   */
  setEstimateOptions(options: PipelineEstimateOptions): void {
    const input = this.estimateInput as unknown as Record<string, unknown>;
    for (const [key, value] of Object.entries(options)) {
      if (value === undefined) delete input[key];
      else input[key] = value;
    }
  }

  /** Replaces the rig (null: none). */
  setRig(rig: DaylightTarget | null): void {
    this.rig = rig;
  }

  /** Pairs with both their patches given: frames are sampled only while there is one at least. */
  get pairCount(): number {
    return this.pairs.completeCount;
  }

  /** Why no pair can be estimated now ('' when one can): every pair lacks a patch, or there are none. */
  get unmeasurableReason(): string {
    return this.pairs.completeCount > 0 ? '' : this.pairs.reason;
  }

  /**
   * New patches (allocates: call when they change, not per frame). Results in flight for the old
   * ones are dropped, tracked image patches take their templates afresh from their outlines, and
   * the filter starts again. A RangeError (the old patches kept) for a pair of two lit or two
   * shadow patches, and for what the sampler refuses.
   */
  setPatches(patches: readonly SamplerPatch[]): void {
    this.checkLive();
    const previous = this.sampler.patches.map((p) => p.source);
    this.sampler.setPatches(patches);
    let pairs: SamplePairs;
    try {
      pairs = new SamplePairs(this.sampler.patches);
    } catch (error) {
      this.sampler.setPatches(previous);
      throw error;
    }
    this.pairs = pairs;
    this.estimateInput.pairs = pairs.pairs;
    this.visibility.length = 0;
    for (let i = 0; i < patches.length; i++) this.visibility.push(null);
    this.filter.reset();
    this.lastFiltered = null;
    this.lastEstimate = null;
    this.lastResultFrame = -1;
    this.lastFilterStatus = 'waiting';
    this.lastEstimateStatus = null;
  }

  /** Runs the loop on the scheduler, asking the source for frames. */
  start(): void {
    this.checkLive();
    if (this.source === null)
      throw new Error(
        'lumbra/gpu: DaylightPipeline.start() needs a source (or call processFrame from your own loop)',
      );
    if (this.scheduler === null)
      throw new Error('lumbra/gpu: no requestAnimationFrame here: pass a scheduler');
    if (this.handle >= 0) return;
    if (this.state === 'idle') this.state = 'running';
    this.handle = this.scheduler.requestAnimationFrame(this.tick);
  }

  /** Stops the loop (results in flight are delivered by the next processFrame or start). */
  stop(): void {
    if (this.handle >= 0) this.scheduler?.cancelAnimationFrame(this.handle);
    this.handle = -1;
    if (this.state === 'running') this.state = 'idle';
  }

  /**
   * Whether the frame of this animation frame will be sampled if handed to processFrame now: a
   * pair has both its patches, it is a k-th frame, and the GPU has finished enough of the frames
   * in flight (pacing). A source can skip uploading a frame nobody wants. Reading it delivers the
   * results that are in (the poll processFrame would do), so ask it at most once before each
   * processFrame.
   */
  get wantsFrame(): boolean {
    if (this.state === 'disposed' || this.state === 'context-lost' || this.samplerLost()) return false;
    if (!this.polled) {
      this.sampler.poll(this.onResult);
      this.polled = true;
    }
    return (
      this.pairs.completeCount > 0 &&
      this.framesSeen % this.sampleEveryNthFrame === 0 &&
      this.sampler.wantsFrame
    );
  }

  /**
   * One frame: delivers the results that are in, then samples `frame` unless there is nothing to
   * sample (null, no texture, no pair with both its patches), it is not a k-th frame, or the GPU is
   * still busy with the frames in flight (pacing: the frame is left out, never queued, so this
   * call never waits for the GPU; `gpuBusyFrames` counts them). Every submitted frame's result
   * is delivered by a later call. Call once per animation frame if you run your own loop.
   * With a worker sampler the frame's `image` is taken in every case (sent, or closed here) and
   * `frame.image` set to null.
   */
  processFrame(frame: SamplerFrame | null): FrameOutcome {
    const outcome = this.process(frame);
    if (outcome !== 'submitted' && frame?.image) {
      frame.image.close();
      frame.image = null;
    }
    return outcome;
  }

  private process(frame: SamplerFrame | null): FrameOutcome {
    this.checkLive();
    if (this.state === 'context-lost' || this.samplerLost()) return 'context-lost';
    if (!this.polled) this.sampler.poll(this.onResult);
    this.polled = false;
    const sampler = this.sampler;
    const inWorker = sampler instanceof WorkerPatchSampler;
    if (frame === null || (inWorker ? !frame.image : frame.texture === null)) return 'no-frame';
    if (this.pairs.completeCount === 0) return 'no-pair';
    if (this.framesSeen++ % this.sampleEveryNthFrame !== 0) return 'not-nth';
    if (!sampler.wantsFrame) {
      this.gpuBusyFrames++;
      // This k-th frame was not sampled: the next one may be.
      this.framesSeen--;
      return 'gpu-busy';
    }
    if (inWorker) {
      sampler.submit(frame, frame.image!);
      frame.image = null;
    } else {
      sampler.submit(frame);
      this.resetState?.();
    }
    return 'submitted';
  }

  /**
   * The sampler's context is lost (the page's: asked at once; the worker's: as it reported), or
   * the worker could not start (its `problem` says why): no frame can be sampled.
   */
  private samplerLost(): boolean {
    const sampler = this.sampler;
    if (sampler instanceof WorkerPatchSampler)
      return sampler.status === 'context-lost' || sampler.status === 'failed';
    return sampler.gl.isContextLost();
  }

  /** Stops, frees the sampler's GPU resources and the source, and drops every listener. */
  dispose(): void {
    if (this.state === 'disposed') return;
    this.stop();
    this.state = 'disposed';
    this.sampler.dispose();
    this.source?.dispose?.();
    this.rig = null;
    this.removeAllListeners();
  }

  private readonly tick = (animationTimeMs: number, xrFrame?: unknown): void => {
    this.handle = this.scheduler!.requestAnimationFrame(this.tick);
    // A frame nobody wants (paced, not a k-th frame, no pair) is not asked for, so not uploaded.
    if (this.wantsFrame) {
      this.processFrame(this.source!.nextFrame(animationTimeMs, xrFrame));
      return;
    }
    // Left out by sampleEveryNthFrame: it still counts as a frame seen.
    if (this.pairs.completeCount > 0 && this.framesSeen % this.sampleEveryNthFrame !== 0) this.framesSeen++;
    this.processFrame(null);
  };

  private readonly onResult = (result: SampleResult): void => {
    if (this.hasListeners('sample')) {
      this.events.sample.result = result;
      this.dispatch(this.events.sample);
    }
    this.reportVisibility(result);
    const sun =
      typeof this.sunDirection === 'function'
        ? this.sunDirection(result.timeUtcMs, result.tag)
        : this.sunDirection;
    let estimate: DaylightEstimate | null = null;
    let sample: DaylightSample;
    const measured = this.pairs.read(result);
    if (measured) {
      const input = this.estimateInput;
      input.sunDirectionWorld = sun;
      input.frameMeanLuminance = result.frameMeanLuminance;
      estimate = estimateDaylight(input, this.estimateTarget);
      this.lastEstimate = estimate;
      sample = estimate;
    } else {
      this.noSample.reason = this.pairs.reason;
      sample = this.noSample;
    }
    // The exposure change is relative to the previous submit: it chains only without a gap.
    const consecutive = this.lastResultFrame >= 0 && result.frame === this.lastResultFrame + 1;
    this.lastResultFrame = result.frame;
    const filtered = this.filter.update(sample, consecutive ? result.exposureChange : Number.NaN);
    this.lastFiltered = filtered;
    const rigInput = this.rigInput;
    for (let c = 0; c < 3; c++) {
      rigInput.sunIrradiance[c] = filtered.sunIrradiance[c]!;
      rigInput.skyIrradiance[c] = filtered.skyIrradiance[c]!;
      rigInput.sunDirectionWorld[c] = sun[c]!;
    }
    rigInput.hasEstimate = filtered.hasEstimate;
    this.rig?.setDaylight(rigInput);
    const estimateEvent = this.events.estimate;
    estimateEvent.frame = result.frame;
    estimateEvent.tag = result.tag;
    estimateEvent.timeUtcMs = result.timeUtcMs;
    estimateEvent.sunDirectionWorld = rigInput.sunDirectionWorld;
    estimateEvent.result = result;
    estimateEvent.estimate = estimate;
    estimateEvent.sample = sample;
    estimateEvent.filtered = filtered;
    estimateEvent.reason = this.reasonOf(filtered, measured ? this.pairs.leftOut : '');
    this.dispatch(estimateEvent);
    if (filtered.status !== this.lastFilterStatus || sample.status !== this.lastEstimateStatus) {
      const e = this.events.statuschange;
      e.previousStatus = this.lastFilterStatus;
      e.status = filtered.status;
      e.estimateStatus = sample.status;
      e.reason = filtered.reason;
      this.lastFilterStatus = filtered.status;
      this.lastEstimateStatus = sample.status;
      this.dispatch(e);
    }
  };

  /** The filter's reason, with the pairs left out beside it (composed only when either changed). */
  private reasonOf(filtered: FilteredDaylight, leftOut: string): string {
    if (leftOut === '') return filtered.reason;
    const cache = this.reasonCache;
    if (cache.filtered !== filtered.reason || cache.leftOut !== leftOut) {
      cache.filtered = filtered.reason;
      cache.leftOut = leftOut;
      cache.reason = `${filtered.reason}; left out: ${leftOut}`;
    }
    return cache.reason;
  }

  private reportVisibility(result: SampleResult): void {
    for (let p = 0; p < result.patches.length; p++) {
      const patch = result.patches[p]!;
      if (patch.visibility === this.visibility[p]) continue;
      const e = this.events.visibilitychange;
      e.patchId = patch.id;
      e.previousVisibility = this.visibility[p]!;
      e.visibility = patch.visibility;
      e.reason = patch.reason;
      this.visibility[p] = patch.visibility;
      this.dispatch(e);
    }
  }

  private readonly onContextLost = (): void => {
    if (this.state === 'disposed') return;
    this.state = 'context-lost';
    this.dispatch(this.events.contextlost);
  };

  private readonly onContextRestored = (): void => {
    if (this.state !== 'context-lost') return;
    this.state = this.handle >= 0 ? 'running' : 'idle';
    this.dispatch(this.events.contextrestored);
  };

  private checkLive(): void {
    if (this.state === 'disposed') throw new Error('lumbra/gpu: DaylightPipeline used after dispose()');
  }
}
