/**
 * The sampling benchmark, in the page: the main thread's time per animation frame for lumbra's
 * GPU sampler *including the upload of the frame*, for each kind of frame source, against the
 * naive way — the same upload, a synchronous `readPixels` of the whole frame and lumbra's own
 * CPU path in JavaScript (decode through the sRGB table, `projectPatch`, `patchStatistics`,
 * `meanRelativeLuminance`) — on the same pixels, in the same page.
 *
 * Sources (all 8-bit sRGB RGBA, rows top-down, the same pixels):
 * - `xr-texture`: a texture already on the GPU (a WebXR camera image): no upload at all;
 * - `video`: a playing `HTMLVideoElement` (a canvas's captureStream), uploaded with texSubImage2D;
 * - `video-worker`: the same video, sampled in a worker (WorkerPatchSampler): the page makes a
 *   `new VideoFrame(video)` and posts it, transferred; upload, passes and read-back are the
 *   worker's (the naive way for it is the video's: upload on the page, readPixels, JS);
 * - `video-frame`: a WebCodecs `VideoFrame` of that video, uploaded with texSubImage2D;
 * - `image-bitmap`: an `ImageBitmap` (what the app's recordings decode to);
 * - `typed-array`: a `Uint8Array` (a frame decoded off the main thread and transferred);
 * - `image-data`: an `ImageData` (what a canvas-based source would hand over: the slow path).
 *
 * Modes, one `requestAnimationFrame` callback per frame doing nothing else (so a Chromium trace
 * of the phase gives each callback's main-thread CPU time; the runner reads it):
 * - `paced`: `DaylightPipeline` decides (`wantsFrame`): the frame is uploaded and submitted only
 *   when the GPU has finished enough of the frames in flight, else the callback only polls;
 * - `unpaced`: every callback uploads, submits and polls (the sampler used without asking);
 * - `naive`: every callback uploads, reads the frame back synchronously and computes in JS.
 */
import { DaylightPipeline } from '../../src/gpu/daylightPipeline.js';
import { PatchSampler } from '../../src/gpu/patchSampler.js';
import { createSamplerFrame, FrameUploader, type SamplerFrame } from '../../src/gpu/samplerFrame.js';
import type { SampleResult } from '../../src/gpu/sampleResult.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import { WorkerPatchSampler } from '../../src/gpu/workerSampler.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import { patchStatistics } from '../../src/radiometry/patchStatistics.js';
import { CLIP_THRESHOLD_LINEAR_FROM_SRGB, SRGB8_TO_LINEAR } from '../../src/radiometry/srgb.js';
import type { RecordingCamera, RecordingPatch } from '../../src/recording/manifest.js';
import { projectPatch } from '../../src/recording/projection.js';
import type { BenchMode, SourceKind } from './samplingKinds.js';
import { stageCosts } from './stageCosts.js';

export type { BenchMode, SourceKind } from './samplingKinds.js';

export interface SamplingBenchArgs {
  width: number;
  height: number;
  camera: RecordingCamera;
  patches: RecordingPatch[];
}

export interface PhaseResult {
  kind: SourceKind | 'empty';
  mode: BenchMode | 'empty';
  /** Wall-clock ms of each callback's work (performance.now, 5 µs: cross-origin isolated). */
  callbackMs: number[];
  /** Per callback: 1 when it uploaded and submitted (or, naive, measured) a frame. */
  sampled: number[];
  /**
   * Paced and unpaced, per sampled callback, wall ms of its parts: the poll (results delivered:
   * read-back copy, estimate, filter, events), the upload, and the submit (footprints, passes,
   * read-back issue).
   */
  pollMs: number[];
  uploadMs: number[];
  submitMs: number[];
  /** Results delivered, read with a wait (fence unsignalled when due), overwritten unpolled. */
  results: number;
  waitedResults: number;
  droppedResults: number;
  /** Paced: frames left out because the GPU was behind. */
  gpuBusyFrames: number;
  /** The last result's frame Ȳ and the patches' robust means (to check the ways agree). */
  frameLuminance: number;
  robustMeans: number[][];
}

interface BenchState {
  args: SamplingBenchArgs;
  gl: WebGL2RenderingContext;
  uploader: FrameUploader;
  frame: SamplerFrame;
  pixels: Uint8Array;
  imageData: ImageData;
  bitmap: ImageBitmap;
  video: HTMLVideoElement;
  videoFrame: VideoFrame;
  /** The `xr-texture` source: the pixels, uploaded once. */
  gpuTexture: WebGLTexture;
  renderer: string;
}

let state: BenchState | null = null;
/** True while a timed callback's work runs (countGlCalls counts only then). */
let inCallback = false;

/** A textured frame (gradient + noise), generated here so no megabytes cross the wire. */
function framePixels(width: number, height: number): Uint8Array {
  const data = new Uint8Array(width * height * 4);
  let seed = 12345;
  for (let i = 0; i < width * height; i++) {
    seed = (Math.imul(seed, 1103515245) + 12345) >>> 0;
    const noise = (seed >>> 24) / 8;
    const x = i % width,
      y = (i / width) | 0;
    data[4 * i] = 60 + (150 * x) / width + noise;
    data[4 * i + 1] = 70 + (120 * y) / height + noise;
    data[4 * i + 2] = 80 + noise;
    data[4 * i + 3] = 255;
  }
  return data;
}

/** Runs `step` once per animation frame until it returns true; resolves with the callback count. */
function animationLoop(step: () => boolean): Promise<number> {
  return new Promise((resolve) => {
    let callbacks = 0;
    const tick = (): void => {
      callbacks++;
      if (step()) resolve(callbacks);
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

async function prepare(args: SamplingBenchArgs): Promise<{ renderer: string; crossOriginIsolated: boolean }> {
  const { width, height } = args;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 4;
  const gl = canvas.getContext('webgl2', { antialias: false, depth: false, stencil: false })!;
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  const pixels = framePixels(width, height);
  const imageData = new ImageData(new Uint8ClampedArray(pixels.buffer as ArrayBuffer), width, height);
  const bitmap = await createImageBitmap(imageData, {
    premultiplyAlpha: 'none',
    colorSpaceConversion: 'none',
  });
  // A real video element: a canvas holding the pixels, captured as a stream.
  const source = document.createElement('canvas');
  source.width = width;
  source.height = height;
  source.getContext('2d')!.putImageData(imageData, 0, 0);
  const video = document.createElement('video');
  video.muted = true;
  video.srcObject = source.captureStream(30);
  await video.play();
  while (video.videoWidth === 0 || video.readyState < 2) await new Promise((r) => setTimeout(r, 20));
  const videoFrame = new VideoFrame(video, { timestamp: 0 });
  const gpuUploader = new FrameUploader(gl);
  const gpuFrame = createSamplerFrame();
  gpuUploader.uploadPixels(pixels, width, height, gpuFrame);
  const uploader = new FrameUploader(gl);
  const frame = createSamplerFrame();
  uploader.uploadPixels(pixels, width, height, frame);
  frame.camera = { worldFromCamera: args.camera.world_from_camera, intrinsics: args.camera.intrinsics };
  state = {
    args,
    gl,
    uploader,
    frame,
    pixels,
    imageData,
    bitmap,
    video,
    videoFrame,
    gpuTexture: gpuFrame.texture!,
    renderer,
  };
  return { renderer, crossOriginIsolated };
}

/** Uploads the frame of `kind` into the frame texture (`xr-texture`: points the frame at it). */
function upload(kind: SourceKind): void {
  const s = state!;
  const { width, height } = s.args;
  switch (kind) {
    case 'xr-texture':
      s.frame.texture = s.gpuTexture;
      return;
    case 'typed-array':
      s.uploader.uploadPixels(s.pixels, width, height, s.frame);
      return;
    case 'video':
    case 'video-worker': // its naive way: the page's upload of the video
      s.uploader.upload(s.video, width, height, s.frame);
      return;
    case 'video-frame':
      s.uploader.upload(s.videoFrame, width, height, s.frame);
      return;
    case 'image-bitmap':
      s.uploader.upload(s.bitmap, width, height, s.frame);
      return;
    case 'image-data':
      s.uploader.upload(s.imageData, width, height, s.frame);
      return;
  }
}

function newResult(kind: PhaseResult['kind'], mode: PhaseResult['mode']): PhaseResult {
  return {
    kind,
    mode,
    callbackMs: [],
    sampled: [],
    pollMs: [],
    uploadMs: [],
    submitMs: [],
    results: 0,
    waitedResults: 0,
    droppedResults: 0,
    gpuBusyFrames: 0,
    frameLuminance: NaN,
    robustMeans: [],
  };
}

function keepLast(out: PhaseResult, result: SampleResult): void {
  out.results++;
  out.frameLuminance = result.frameMeanLuminance;
  out.robustMeans = result.patches.map((p) => [...p.statistics.robustMean]);
}

function patchesOf(
  args: SamplingBenchArgs,
): { id: string; label: 'lit' | 'shadow'; pair: string; shape: RecordingPatch['shape'] }[] {
  return args.patches.map((p) => ({ id: p.id, label: p.label, pair: p.pair, shape: p.shape }));
}

/** The sampler's implementation a phase uses: this tree's, or a baseline's (`--baseline REF`). */
export type Implementation = 'current' | 'baseline';
interface GpuModule {
  DaylightPipeline: typeof DaylightPipeline;
  PatchSampler: typeof PatchSampler;
}
const implementations: Record<Implementation, GpuModule | null> = {
  current: { DaylightPipeline, PatchSampler },
  baseline: null,
};

/** Loads the baseline's lumbra/gpu (a tree exported under tmp/ by the runner). */
async function loadBaseline(url: string): Promise<void> {
  implementations.baseline = (await import(/* @vite-ignore */ url)) as GpuModule;
}

/** Warm-up: at least this many callbacks, and until this many frames were sampled (JIT, capacity). */
const WARMUP_SAMPLED_FRAMES = 24;
const WARMUP_MAX_CALLBACKS = 400;

/**
 * `callbacks` animation frames of one source kind and mode, after a warm-up of at least
 * `warmup` callbacks (and WARMUP_SAMPLED_FRAMES sampled frames) with the same pipeline or
 * sampler, so that what is measured is the steady state: code optimised by the JIT, targets grown
 * to the frame's size (the first submit's render targets and their synchronous completeness
 * checks are set-up, not a frame's cost). Each measured callback is labelled in the trace with
 * `console.timeStamp(label)`, the runner's key to its CPU time.
 */
async function runPhase(
  kind: SourceKind,
  mode: 'paced' | 'unpaced',
  callbacks: number,
  label: string,
  warmup = 10,
  implementation: Implementation = 'current',
): Promise<PhaseResult> {
  if (kind === 'video-worker') return runWorkerPhase(mode, callbacks, label, warmup);
  const s = state!;
  const gpu = implementations[implementation];
  if (gpu === null) throw new Error(`the ${implementation} implementation is not loaded`);
  const out = newResult(kind, mode);
  let measuring = false;
  const onResult = (r: SampleResult): void => {
    if (measuring) keepLast(out, r);
  };
  let sampledInWarmUp = 0;
  const warmedUp = (n: number): boolean =>
    n >= WARMUP_MAX_CALLBACKS || (n >= warmup && sampledInWarmUp >= WARMUP_SAMPLED_FRAMES);
  if (mode === 'paced') {
    const pipeline = new gpu.DaylightPipeline({
      gl: s.gl,
      patches: patchesOf(s.args),
      sunDirectionWorld: [0, 1, 0],
    });
    pipeline.addEventListener('sample', (e) => onResult(e.result));
    try {
      let n = 0;
      await animationLoop(() => {
        const wanted = pipeline.wantsFrame;
        if (wanted) upload(kind);
        pipeline.processFrame(wanted ? s.frame : null);
        if (wanted) sampledInWarmUp++;
        return warmedUp(++n);
      });
      const waited0 = pipeline.sampler.waitedResults;
      const dropped0 = pipeline.sampler.droppedResults;
      const busy0 = pipeline.gpuBusyFrames;
      measuring = true;
      n = 0;
      await animationLoop(() => {
        inCallback = true;
        const t0 = performance.now();
        const wanted = pipeline.wantsFrame;
        const t1 = performance.now();
        if (wanted) upload(kind);
        const t2 = performance.now();
        pipeline.processFrame(wanted ? s.frame : null);
        const t3 = performance.now();
        out.callbackMs.push(t3 - t0);
        inCallback = false;
        if (wanted) {
          out.pollMs.push(t1 - t0);
          out.uploadMs.push(t2 - t1);
          out.submitMs.push(t3 - t2);
        }
        out.sampled.push(wanted ? 1 : 0);
        console.timeStamp(label);
        return ++n >= callbacks;
      });
      // Drain: the results in flight are delivered (outside the timed callbacks).
      for (let i = 0; i < 200 && pipeline.sampler.framesInFlight > 0; i++) {
        await new Promise((r) => requestAnimationFrame(r));
        pipeline.processFrame(null);
      }
      out.waitedResults = pipeline.sampler.waitedResults - waited0;
      out.droppedResults = pipeline.sampler.droppedResults - dropped0;
      out.gpuBusyFrames = pipeline.gpuBusyFrames - busy0;
    } finally {
      pipeline.dispose();
    }
    return out;
  }
  const sampler = new gpu.PatchSampler(s.gl);
  sampler.setPatches(patchesOf(s.args));
  try {
    let n = 0;
    await animationLoop(() => {
      upload(kind);
      sampler.submit(s.frame);
      sampler.poll(onResult);
      sampledInWarmUp++;
      return warmedUp(++n);
    });
    // Unpaced, the warm-up leaves the GPU behind: let it catch up so each phase starts alike.
    for (let i = 0; i < 200 && sampler.framesInFlight > 0; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      sampler.poll(onResult);
    }
    const waited0 = sampler.waitedResults;
    const dropped0 = sampler.droppedResults;
    measuring = true;
    n = 0;
    await animationLoop(() => {
      inCallback = true;
      const t0 = performance.now();
      upload(kind);
      const t1 = performance.now();
      sampler.submit(s.frame);
      const t2 = performance.now();
      sampler.poll(onResult);
      const t3 = performance.now();
      out.callbackMs.push(t3 - t0);
      inCallback = false;
      out.uploadMs.push(t1 - t0);
      out.submitMs.push(t2 - t1);
      out.pollMs.push(t3 - t2);
      out.sampled.push(1);
      console.timeStamp(label);
      return ++n >= callbacks;
    });
    for (let i = 0; i < 200 && sampler.framesInFlight > 0; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      sampler.poll(onResult);
    }
    out.waitedResults = sampler.waitedResults - waited0;
    out.droppedResults = sampler.droppedResults - dropped0;
  } finally {
    sampler.dispose();
  }
  return out;
}

/**
 * `video-worker`: WorkerPatchSampler. Paced: poll, and when it wants a frame, `new VideoFrame(video)`
 * and submit (transferred; the worker closes it). Unpaced: every callback makes and posts one.
 * The results' messages arrive outside the callbacks: the runner counts those tasks too.
 */
async function runWorkerPhase(
  mode: 'paced' | 'unpaced',
  callbacks: number,
  label: string,
  warmup: number,
): Promise<PhaseResult> {
  const s = state!;
  const out = newResult('video-worker', mode);
  const worker = new WorkerPatchSampler();
  let measuring = false;
  const onResult = (r: SampleResult): void => {
    if (measuring) keepLast(out, r);
  };
  let timestamp = 0;
  const step = (): boolean => {
    worker.poll(onResult);
    if (mode === 'paced' && !worker.wantsFrame) return false;
    worker.submit(s.frame, new VideoFrame(s.video, { timestamp: timestamp++ }));
    return true;
  };
  try {
    await worker.ready;
    worker.setPatches(patchesOf(s.args));
    let n = 0;
    let sampledInWarmUp = 0;
    await animationLoop(() => {
      if (step()) sampledInWarmUp++;
      n++;
      return n >= WARMUP_MAX_CALLBACKS || (n >= warmup && sampledInWarmUp >= WARMUP_SAMPLED_FRAMES);
    });
    for (let i = 0; i < 400 && worker.framesInFlight > 0; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      worker.poll(onResult);
    }
    const waited0 = worker.waitedResults;
    const dropped0 = worker.droppedResults;
    measuring = true;
    n = 0;
    await animationLoop(() => {
      inCallback = true;
      const t0 = performance.now();
      const sampled = step();
      out.callbackMs.push(performance.now() - t0);
      inCallback = false;
      out.sampled.push(sampled ? 1 : 0);
      console.timeStamp(label);
      return ++n >= callbacks;
    });
    for (let i = 0; i < 400 && worker.framesInFlight > 0; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      worker.poll(onResult);
    }
    out.waitedResults = worker.waitedResults - waited0;
    out.droppedResults = worker.droppedResults - dropped0;
  } finally {
    worker.dispose();
  }
  return out;
}

/**
 * A sampler's start on the page: the constructor (programs, targets, warm-up draws), then its first
 * and second submits of the xr-texture frame on the next animation frames (wall ms). The first
 * submit grows the targets to the frame's size.
 */
async function firstSubmits(
  implementation: Implementation = 'current',
): Promise<{ constructMs: number; firstSubmitMs: number; secondSubmitMs: number }> {
  const s = state!;
  const gpu = implementations[implementation]!;
  const t0 = performance.now();
  const sampler = new gpu.PatchSampler(s.gl);
  const constructMs = performance.now() - t0;
  sampler.setPatches(patchesOf(s.args));
  s.frame.texture = s.gpuTexture;
  const times: number[] = [];
  try {
    for (let i = 0; i < 2; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      const t = performance.now();
      sampler.submit(s.frame);
      times.push(performance.now() - t);
    }
    for (let i = 0; i < 400 && sampler.framesInFlight > 0; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      sampler.poll();
    }
  } finally {
    sampler.dispose();
  }
  return { constructMs, firstSubmitMs: times[0]!, secondSubmitMs: times[1]! };
}

/** The naive way: the same upload, then readPixels of the whole frame and the CPU path. */
async function runNaive(kind: SourceKind, callbacks: number, label: string): Promise<PhaseResult> {
  const s = state!;
  const { gl, args } = s;
  const { width, height } = args;
  const out = newResult(kind, 'naive');
  const framebuffer = gl.createFramebuffer()!;
  const rgba = new Uint8Array(width * height * 4);
  const image: LinearImage = {
    width,
    height,
    data: new Float32Array(width * height * 3),
    clipThresholdLinear: CLIP_THRESHOLD_LINEAR_FROM_SRGB,
  };
  const recordingFrame = { camera: args.camera };
  let n = 0;
  await animationLoop(() => {
    const t0 = performance.now();
    upload(kind);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, s.frame.texture, 0);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
    const data = image.data;
    for (let p = 0, o = 0; p < width * height; p++, o += 4) {
      data[3 * p] = SRGB8_TO_LINEAR[rgba[o]!]!;
      data[3 * p + 1] = SRGB8_TO_LINEAR[rgba[o + 1]!]!;
      data[3 * p + 2] = SRGB8_TO_LINEAR[rgba[o + 2]!]!;
    }
    out.frameLuminance = meanRelativeLuminance(image);
    out.robustMeans = args.patches.map(
      (patch) => patchStatistics(image, projectPatch(patch, recordingFrame).pixelIndices).robustMean,
    );
    out.results++;
    out.callbackMs.push(performance.now() - t0);
    out.sampled.push(1);
    console.timeStamp(label);
    return ++n >= callbacks;
  });
  gl.deleteFramebuffer(framebuffer);
  return out;
}

/** `callbacks` animation-frame callbacks that do nothing: the baseline cost of a callback itself. */
async function runEmpty(callbacks: number, label: string): Promise<PhaseResult> {
  const out = newResult('empty', 'empty');
  let n = 0;
  await animationLoop(() => {
    console.timeStamp(label);
    out.callbackMs.push(0);
    out.sampled.push(0);
    return ++n >= callbacks;
  });
  return out;
}

function finish(): void {
  if (state === null) return;
  state.uploader.dispose();
  state.videoFrame.close();
  state.bitmap.close();
  state.video.pause();
  state.video.srcObject = null;
  state.gl.getExtension('WEBGL_lose_context')?.loseContext();
  state = null;
}

const w = window as unknown as { scenarios: unknown; __pageReady: boolean };
w.scenarios = { prepare, loadBaseline, runPhase, runNaive, runEmpty, firstSubmits, finish };
w.__pageReady = true;

/**
 * The GL calls of one phase, counted by name (bench/sampling-profile.ts): every method of the
 * context is wrapped for the phase (on the instance; the prototype is untouched) and unwrapped
 * after. The counts are per callback.
 */
async function countGlCalls(
  kind: SourceKind,
  mode: 'paced' | 'unpaced',
  callbacks: number,
  implementation: Implementation = 'current',
): Promise<{ perCallback: Record<string, number>; sampled: number }> {
  const gl = state!.gl as unknown as Record<string, unknown>;
  const counts: Record<string, number> = {};
  const names: string[] = [];
  for (const name of Object.getOwnPropertyNames(WebGL2RenderingContext.prototype)) {
    const descriptor = Object.getOwnPropertyDescriptor(WebGL2RenderingContext.prototype, name);
    if (!descriptor || typeof descriptor.value !== 'function' || name === 'constructor') continue;
    const original = descriptor.value as (...a: unknown[]) => unknown;
    names.push(name);
    gl[name] = (...a: unknown[]): unknown => {
      if (inCallback) counts[name] = (counts[name] ?? 0) + 1;
      return original.apply(gl, a);
    };
  }
  try {
    const out = await runPhase(kind, mode, callbacks, 'count', 10, implementation);
    const sampled = out.sampled.reduce((a, b) => a + b, 0);
    const perCallback: Record<string, number> = {};
    for (const [name, n] of Object.entries(counts)) perCallback[name] = n / callbacks;
    return { perCallback, sampled };
  } finally {
    for (const name of names) delete gl[name];
  }
}
(w.scenarios as Record<string, unknown>).countGlCalls = countGlCalls;
(w.scenarios as Record<string, unknown>).stageCosts = stageCosts;
