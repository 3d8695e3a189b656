/**
 * WorkerPatchSampler: PatchSampler's measurements with the sampling off the page's thread. The
 * sampler runs in a worker (samplerWorker.ts) on a WebGL2 context of its own (an OffscreenCanvas);
 * the page hands over each frame as a `VideoFrame` (or `ImageBitmap`), transferred, not copied:
 *
 *   const sampler = new WorkerPatchSampler({ maxLatencyFrames: 2 });
 *   await sampler.ready;                      // the worker's context and shaders
 *   sampler.setPatches(patches);
 *   // each animation frame:
 *   sampler.poll(onResult);                   // results that have come back
 *   if (sampler.wantsFrame) sampler.submit(frame, new VideoFrame(video));  // the frame is closed for you
 *
 * The page's cost of a frame is `new VideoFrame(video)` (a reference to the decoder's or camera's
 * buffer, no pixel copy) and one postMessage; the upload, the ~26 passes and the read-back are
 * the worker's (bench/sampling.bench.ts, `video-worker`). Results are those of `PatchSampler`
 * (`SampleResult`, the same numbers: test/gpu/workerSampler.test.ts), delivered by `poll` in
 * order, one message later than on the page. Unlike PatchSampler's, each result is a fresh
 * object (a structured clone from the worker): keeping one does not pin anything, and the page
 * allocates one small object graph per result.
 *
 * Pacing is the same: `wantsFrame` is false while `maxLatencyFrames` frames are in flight (posted
 * and not yet answered), so a caller who submits only then never queues frames. Where a worker
 * cannot have WebGL2 (no OffscreenCanvas), `ready` rejects with the reason: sample on the page.
 */
import type { PatchSamplerOptions } from './patchSampler.js';
import { DEFAULT_PATCH_SAMPLER_OPTIONS } from './patchSampler.js';
import type { SampleResult } from './sampleResult.js';
import type { SamplerFrame } from './samplerFrame.js';
import { preparePatches, type PreparedPatch, type SamplerPatch } from './samplerPatch.js';
import type { SamplerWorkerReply, SamplerWorkerRequest, WorkerFrameImage } from './samplerWorkerMessages.js';
import { TypedEventEmitter, type TypedEvent } from './typedEvents.js';
import type { SamplerEventMap } from './patchSampler.js';

export type { WorkerFrameImage } from './samplerWorkerMessages.js';

export interface WorkerPatchSamplerOptions extends Partial<PatchSamplerOptions> {
  /**
   * Makes the worker (default: lumbra's samplerWorker module beside this one, as a module
   * worker). A bundler that does not follow `new URL(…, import.meta.url)` can pass its own.
   */
  createWorker?: () => Worker;
}

export type WorkerSamplerStatus = 'starting' | 'ready' | 'context-lost' | 'failed' | 'disposed';

export class WorkerPatchSampler extends TypedEventEmitter<SamplerEventMap> {
  readonly options: Readonly<PatchSamplerOptions>;
  /** Resolves once the worker has its context and programs; rejects with why it cannot. */
  readonly ready: Promise<void>;
  /** The worker's WebGL renderer (once ready). */
  renderer = '';
  /** Why the worker cannot sample ('' while it can). */
  problem = '';
  /** Results the worker read with a wait, or overwrote unpolled (its sampler's counts). */
  waitedResults = 0;
  droppedResults = 0;
  private state: WorkerSamplerStatus = 'starting';
  private readonly worker: Worker;
  private prepared: PreparedPatch[] = [];
  private generation = 0;
  private posted = 0;
  private answered = 0;
  private readonly queue: SampleResult[] = [];
  private readonly lostEvent: TypedEvent<'contextlost'> = { type: 'contextlost' };
  private readonly restoredEvent: TypedEvent<'contextrestored'> = { type: 'contextrestored' };
  /** The frame message, reused (its fields are set per frame; postMessage clones it). */
  private readonly message: Extract<SamplerWorkerRequest, { type: 'frame' }> = {
    type: 'frame',
    generation: 0,
    image: null as unknown as WorkerFrameImage,
    width: 0,
    height: 0,
    encoding: 'srgb',
    bottomUp: false,
    clipThresholdLinear: undefined,
    camera: null,
    timeUtcMs: 0,
    tag: -1,
  };
  private readonly transfer: Transferable[] = [];

  constructor(options: WorkerPatchSamplerOptions = {}) {
    super();
    const { createWorker, ...samplerOptions } = options;
    this.options = Object.freeze({ ...DEFAULT_PATCH_SAMPLER_OPTIONS, ...samplerOptions });
    this.worker = createWorker
      ? createWorker()
      : new Worker(new URL('./samplerWorker.js', import.meta.url), { type: 'module' });
    this.ready = new Promise<void>((resolve, reject) => {
      this.worker.onmessage = (event: MessageEvent<SamplerWorkerReply>): void => {
        const m = event.data;
        if (m.type === 'ready') {
          this.renderer = m.renderer;
          if (this.state === 'starting') this.state = 'ready';
          resolve();
        } else if (m.type === 'error') {
          this.fail(m.message);
          reject(new Error(m.message));
        } else this.onReply(m);
      };
      this.worker.onerror = (event: ErrorEvent): void => {
        event.preventDefault();
        const message = `the sampler's worker failed (${event.message || 'it could not be loaded'})`;
        this.fail(message);
        reject(new Error(message));
      };
    });
    // A caller who never awaits `ready` still sees `problem`; no unhandled rejection.
    this.ready.catch(() => undefined);
    this.post({ type: 'init', options: samplerOptions });
  }

  get status(): WorkerSamplerStatus {
    return this.state;
  }

  /** True once the worker is ready, while its context is not lost. */
  get isReady(): boolean {
    return this.state === 'ready';
  }

  /** Frames posted whose results have not come back (nor been refused) yet. */
  get framesInFlight(): number {
    return this.posted - this.answered;
  }

  /** Frames submitted so far. */
  get submittedFrames(): number {
    return this.posted;
  }

  /** Pacing, as PatchSampler's: a frame submitted now keeps fewer than maxLatencyFrames in flight. */
  get wantsFrame(): boolean {
    return this.isReady && this.framesInFlight < this.options.maxLatencyFrames;
  }

  /** @internal The prepared patches (the same validation as PatchSampler's, on the page). */
  get patches(): readonly PreparedPatch[] {
    return this.prepared;
  }

  /** As PatchSampler.setPatches; results in flight for the old patches are dropped. */
  setPatches(patches: readonly SamplerPatch[]): void {
    this.checkLive();
    this.prepared = preparePatches(patches, this.options.minPixelCount, this.options.discVertexCount);
    this.generation++;
    this.queue.length = 0;
    this.post({ type: 'patches', generation: this.generation, patches });
  }

  /** As PatchSampler.setWorldPatchOffset (from the worker's next frame on). */
  setWorldPatchOffset(index: number, offsetWorld: Readonly<ArrayLike<number>>): void {
    this.checkLive();
    const prepared = this.prepared[index];
    if (!prepared?.isWorld) throw new RangeError(`setWorldPatchOffset: patch ${index} is not a world patch`);
    prepared.footprint.setWorldOffset(offsetWorld[0]!, offsetWorld[1]!, offsetWorld[2]!);
    this.post({
      type: 'world-offset',
      index,
      offsetWorld: [offsetWorld[0]!, offsetWorld[1]!, offsetWorld[2]!],
    });
  }

  /** As PatchSampler.setPatchSkyVisibility. */
  setPatchSkyVisibility(index: number, skyVisibility: number): void {
    this.checkLive();
    const prepared = this.prepared[index];
    if (!prepared) throw new RangeError(`setPatchSkyVisibility: there is no patch ${index}`);
    if (!(skyVisibility >= 0 && skyVisibility <= 1))
      throw new RangeError(`setPatchSkyVisibility: ${skyVisibility} is not in [0, 1]`);
    prepared.skyVisibility = skyVisibility;
    this.post({ type: 'sky-visibility', index, skyVisibility });
  }

  /**
   * Sends `image` (this frame's pixels, `frame.width` × `frame.height`) to the worker with
   * `frame`'s description (camera, time, tag, encoding; `frame.texture` is not used). The image is
   * transferred and closed by the worker: do not use it afterwards. Returns the frame's number, or
   * −1 (the image closed here) when the worker is not ready.
   */
  submit(frame: SamplerFrame, image: WorkerFrameImage): number {
    this.checkLive();
    const { width, height } = frame;
    if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0) {
      image.close();
      throw new RangeError(`submit: frame size ${width}×${height} is not positive integers`);
    }
    if (!this.isReady) {
      image.close();
      return -1;
    }
    const m = this.message;
    m.generation = this.generation;
    m.image = image;
    m.width = width;
    m.height = height;
    m.encoding = frame.encoding;
    m.bottomUp = frame.bottomUp;
    m.clipThresholdLinear = frame.clipThresholdLinear;
    m.camera = frame.camera;
    m.timeUtcMs = frame.timeUtcMs;
    m.tag = frame.tag;
    this.transfer[0] = image;
    this.worker.postMessage(m, this.transfer);
    m.image = null as unknown as WorkerFrameImage;
    m.camera = null;
    return this.posted++;
  }

  /** Delivers the results that have come back, oldest first; returns the newest (null if none). */
  poll(onResult?: (result: SampleResult) => void): SampleResult | null {
    if (this.queue.length === 0) return null;
    let newest: SampleResult | null = null;
    // Shifted one by one: onResult may call setPatches, which empties the queue.
    while (this.queue.length > 0) {
      newest = this.queue.shift()!;
      onResult?.(newest);
    }
    return newest;
  }

  /** Ends the worker (its context and every GPU resource go with it). Safe to call twice. */
  dispose(): void {
    if (this.state === 'disposed') return;
    this.state = 'disposed';
    this.post({ type: 'dispose' });
    this.worker.terminate();
    this.queue.length = 0;
    this.removeAllListeners();
  }

  private onReply(m: Exclude<SamplerWorkerReply, { type: 'ready' } | { type: 'error' }>): void {
    if (this.state === 'disposed') return;
    if (m.type === 'contextlost') {
      if (this.state === 'ready') this.state = 'context-lost';
      this.dispatch(this.lostEvent);
      return;
    }
    if (m.type === 'contextrestored') {
      if (this.state === 'context-lost') this.state = 'ready';
      this.dispatch(this.restoredEvent);
      return;
    }
    this.answered = m.framesAnswered;
    this.waitedResults = m.waitedResults;
    this.droppedResults = m.droppedResults;
    if (m.generation !== this.generation) return; // measured for patches replaced since
    for (const result of m.results) this.queue.push(result);
  }

  private fail(message: string): void {
    if (this.state === 'disposed') return;
    this.problem = message;
    this.state = 'failed';
  }

  private post(message: SamplerWorkerRequest): void {
    if (this.state === 'failed' && message.type !== 'dispose') return;
    this.worker.postMessage(message);
  }

  private checkLive(): void {
    if (this.state === 'disposed') throw new Error('lumbra/gpu: WorkerPatchSampler used after dispose()');
  }
}
