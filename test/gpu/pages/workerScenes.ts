/**
 * WorkerPatchSampler against PatchSampler on the page (test/gpu/workerSampler.test.ts): the same
 * frames, as VideoFrames (of bitmaps of the fixture's frames, and of a playing video element
 * showing one of them), sampled both ways; the results come back as plain data for the test to
 * compare. Every wait is for a condition (results in, `wantsFrame`, a presented video frame).
 */
import { DaylightPipeline, type EstimateEvent } from '../../../src/gpu/daylightPipeline.js';
import { PatchSampler } from '../../../src/gpu/patchSampler.js';
import { createSamplerFrame, FrameUploader } from '../../../src/gpu/samplerFrame.js';
import type { SamplerPatch } from '../../../src/gpu/samplerPatch.js';
import type { SampleResult } from '../../../src/gpu/sampleResult.js';
import { WorkerPatchSampler } from '../../../src/gpu/workerSampler.js';
import { WorkerVideoSource } from '../../../src/gpu/frameSource.js';
import type { FrameArgs } from './gpuScenes.js';
import { bytesFromBase64, createContext, destroyContext, nextFrame } from './gpuPageTools.js';

export interface BothWaysArgs {
  frames: FrameArgs[];
  patches: SamplerPatch[];
  /** Also sample this many frames of a video element showing frame 0 (new VideoFrame(video)). */
  videoFrames: number;
}

export interface BothWaysResult {
  page: SampleResult[];
  worker: SampleResult[];
  workerRenderer: string;
  workerWaited: number;
  workerDropped: number;
}

/** Until `done()` or `limitMs` (then the test sees too few results and says so). */
async function until(done: () => boolean, step: () => void, limitMs = 60_000): Promise<void> {
  const start = performance.now();
  while (!done() && performance.now() - start < limitMs) {
    await nextFrame();
    step();
  }
}

async function videoOf(frame: FrameArgs): Promise<{ video: HTMLVideoElement; stop(): void }> {
  const canvas = document.createElement('canvas');
  canvas.width = frame.width;
  canvas.height = frame.height;
  const context = canvas.getContext('2d')!;
  const image = new ImageData(
    new Uint8ClampedArray(bytesFromBase64(frame.pixels).buffer as ArrayBuffer),
    frame.width,
    frame.height,
  );
  context.putImageData(image, 0, 0);
  const video = document.createElement('video');
  video.muted = true;
  video.srcObject = canvas.captureStream(30);
  // The captured track sends a frame when the canvas changes: redraw it every animation frame.
  let running = true;
  const redraw = (): void => {
    if (!running) return;
    context.putImageData(image, 0, 0);
    requestAnimationFrame(redraw);
  };
  requestAnimationFrame(redraw);
  await video.play();
  await new Promise<void>((resolve) => {
    const presented = (): void => {
      if (video.readyState >= 2 && video.videoWidth > 0) resolve();
      else video.requestVideoFrameCallback(presented);
    };
    video.requestVideoFrameCallback(presented);
  });
  return {
    video,
    stop() {
      running = false;
      video.pause();
      video.srcObject = null;
    },
  };
}

async function sampleBothWays(args: BothWaysArgs): Promise<BothWaysResult> {
  // The frames, as VideoFrames: one for each way (a clone shares the pixels; each is closed once).
  const frames: { image: VideoFrame; camera: FrameArgs['camera']; width: number; height: number }[] = [];
  for (const [i, f] of args.frames.entries()) {
    const data = new ImageData(
      new Uint8ClampedArray(bytesFromBase64(f.pixels).buffer as ArrayBuffer),
      f.width,
      f.height,
    );
    const bitmap = await createImageBitmap(data, { premultiplyAlpha: 'none', colorSpaceConversion: 'none' });
    frames.push({
      image: new VideoFrame(bitmap, { timestamp: i }),
      camera: f.camera,
      width: f.width,
      height: f.height,
    });
    bitmap.close();
  }
  if (args.videoFrames > 0) {
    const source = await videoOf(args.frames[0]!);
    for (let i = 0; i < args.videoFrames; i++) {
      const image = new VideoFrame(source.video, { timestamp: 1000 + i });
      frames.push({
        image,
        camera: args.frames[0]!.camera,
        width: image.displayWidth,
        height: image.displayHeight,
      });
    }
    source.stop();
  }
  const { canvas, gl } = createContext();
  const sampler = new PatchSampler(gl);
  const uploader = new FrameUploader(gl);
  const worker = new WorkerPatchSampler();
  const frame = createSamplerFrame();
  const page: SampleResult[] = [];
  const fromWorker: SampleResult[] = [];
  try {
    await worker.ready;
    sampler.setPatches(args.patches);
    worker.setPatches(args.patches);
    // structuredClone, as the worker's come (JSON would turn NaN into null).
    const collect = (r: SampleResult): void => void page.push(structuredClone(r));
    const collectWorker = (r: SampleResult): void => void fromWorker.push(r);
    for (const [i, f] of frames.entries()) {
      frame.camera = f.camera;
      frame.tag = i;
      frame.timeUtcMs = 1_700_000_000_000 + i;
      // The worker's frame first (a clone): the page's upload then closes nothing it needs.
      await until(
        () => worker.wantsFrame,
        () => worker.poll(collectWorker),
      );
      frame.width = f.width;
      frame.height = f.height;
      worker.submit(frame, f.image.clone());
      uploader.upload(f.image, f.width, f.height, frame);
      f.image.close();
      sampler.submit(frame);
      await nextFrame();
      sampler.poll(collect);
      worker.poll(collectWorker);
    }
    await until(
      () => page.length >= frames.length && fromWorker.length >= frames.length,
      () => {
        sampler.poll(collect);
        worker.poll(collectWorker);
      },
    );
    return {
      page,
      worker: fromWorker,
      workerRenderer: worker.renderer,
      workerWaited: worker.waitedResults,
      workerDropped: worker.droppedResults,
    };
  } finally {
    for (const f of frames) f.image.close();
    worker.dispose();
    uploader.dispose();
    sampler.dispose();
    destroyContext(canvas, gl);
  }
}

export interface PipelineEstimateLog {
  tag: number;
  status: string;
  sunIrradiance: number[];
  skyIrradiance: number[];
  filteredSun: number[];
  filteredSky: number[];
}

/**
 * Two DaylightPipelines on the same frames (VideoFrames of bitmaps of `args.frames`, each frame
 * handed to both): one sampling on the page, one with a WorkerPatchSampler; their estimate events.
 */
async function pipelineBothWays(
  args: BothWaysArgs,
): Promise<{ page: PipelineEstimateLog[]; worker: PipelineEstimateLog[] }> {
  const { canvas, gl } = createContext();
  const sun: [number, number, number] = [0.3, 0.8, 0.52];
  const onPage = new DaylightPipeline({ gl, patches: args.patches, sunDirectionWorld: sun });
  const inWorker = new DaylightPipeline({
    workerSampler: new WorkerPatchSampler(),
    patches: args.patches,
    sunDirectionWorld: sun,
  });
  const uploader = new FrameUploader(gl);
  const pageFrame = createSamplerFrame();
  const workerFrame = createSamplerFrame();
  const logOf = (into: PipelineEstimateLog[]) => (e: EstimateEvent) =>
    void into.push({
      tag: e.tag,
      status: e.sample.status,
      sunIrradiance: e.estimate ? [...e.estimate.sunIrradiance] : [],
      skyIrradiance: e.estimate ? [...e.estimate.skyIrradiance] : [],
      filteredSun: [...e.filtered.sunIrradiance],
      filteredSky: [...e.filtered.skyIrradiance],
    });
  const page: PipelineEstimateLog[] = [];
  const worker: PipelineEstimateLog[] = [];
  onPage.addEventListener('estimate', logOf(page));
  inWorker.addEventListener('estimate', logOf(worker));
  try {
    await (inWorker.sampler as WorkerPatchSampler).ready;
    for (const [i, f] of args.frames.entries()) {
      const data = new ImageData(
        new Uint8ClampedArray(bytesFromBase64(f.pixels).buffer as ArrayBuffer),
        f.width,
        f.height,
      );
      const bitmap = await createImageBitmap(data, {
        premultiplyAlpha: 'none',
        colorSpaceConversion: 'none',
      });
      const image = new VideoFrame(bitmap, { timestamp: i });
      bitmap.close();
      for (const frame of [pageFrame, workerFrame]) {
        frame.camera = f.camera;
        frame.tag = i;
        frame.timeUtcMs = 1_700_000_000_000 + i;
        frame.width = f.width;
        frame.height = f.height;
      }
      // Each pipeline takes its frame when it wants one (pacing): wait for both, then hand over.
      // (wantsFrame polls: read once per processFrame, the null ones in between included.)
      await until(
        () => inWorker.wantsFrame && onPage.wantsFrame,
        () => {
          inWorker.processFrame(null);
          onPage.processFrame(null);
        },
      );
      workerFrame.image = image.clone();
      inWorker.processFrame(workerFrame);
      uploader.upload(image, f.width, f.height, pageFrame);
      image.close();
      onPage.processFrame(pageFrame);
      await nextFrame();
    }
    await until(
      () => page.length >= args.frames.length && worker.length >= args.frames.length,
      () => {
        onPage.processFrame(null);
        inWorker.processFrame(null);
      },
    );
    return { page, worker };
  } finally {
    inWorker.dispose();
    onPage.dispose();
    uploader.dispose();
    destroyContext(canvas, gl);
  }
}

export interface WorkerLoopArgs {
  frame: FrameArgs;
  patches: SamplerPatch[];
  sunDirectionWorld: [number, number, number];
  estimates: number;
}

/**
 * A DaylightPipeline sampling in a worker, on its own loop (`start()`), fed by WorkerVideoSource
 * from a playing video of `args.frame` (redrawn every animation frame, so the video presents new
 * frames of the same picture): its first `args.estimates` estimates.
 */
async function workerLoop(
  args: WorkerLoopArgs,
): Promise<{ estimates: PipelineEstimateLog[]; submitted: number }> {
  const source = await videoOf(args.frame);
  const pipeline = new DaylightPipeline({
    workerSampler: new WorkerPatchSampler(),
    source: new WorkerVideoSource(source.video, args.frame.camera),
    patches: args.patches,
    sunDirectionWorld: args.sunDirectionWorld,
  });
  const estimates: PipelineEstimateLog[] = [];
  try {
    await new Promise<void>((resolve, reject) => {
      pipeline.addEventListener('estimate', (e) => {
        estimates.push({
          tag: e.tag,
          status: e.sample.status,
          sunIrradiance: e.estimate ? [...e.estimate.sunIrradiance] : [],
          skyIrradiance: e.estimate ? [...e.estimate.skyIrradiance] : [],
          filteredSun: [...e.filtered.sunIrradiance],
          filteredSky: [...e.filtered.skyIrradiance],
        });
        if (estimates.length >= args.estimates) resolve();
      });
      (pipeline.sampler as WorkerPatchSampler).ready.catch(reject);
      pipeline.start();
    });
    return { estimates, submitted: pipeline.sampler.submittedFrames };
  } finally {
    pipeline.dispose();
    source.stop();
  }
}

/**
 * A worker that cannot start (its module throws as it loads): `ready` rejects, the sampler says
 * why, takes no frame (the image is closed), and a pipeline on it says 'context-lost'.
 */
async function failingWorker(): Promise<FailingWorkerLog> {
  const url = URL.createObjectURL(
    new Blob(['throw new Error("no sampler here");'], { type: 'text/javascript' }),
  );
  const sampler = new WorkerPatchSampler({ createWorker: () => new Worker(url, { type: 'module' }) });
  let rejected = '';
  try {
    await sampler.ready;
  } catch (error) {
    rejected = error instanceof Error ? error.message : String(error);
  }
  const frame = createSamplerFrame();
  frame.width = frame.height = 2;
  const canvas = new OffscreenCanvas(2, 2);
  canvas.getContext('2d')!.fillRect(0, 0, 2, 2); // a canvas with pixels: a VideoFrame needs them
  const image = new VideoFrame(canvas, { timestamp: 0 });
  const submitted = sampler.submit(frame, image);
  const imageClosed = image.format === null; // a closed VideoFrame has no format
  const pipeline = new DaylightPipeline({
    workerSampler: sampler,
    patches: [],
    sunDirectionWorld: [0, 1, 0],
  });
  frame.image = new VideoFrame(canvas, { timestamp: 1 });
  const outcome = pipeline.processFrame(frame);
  const log = { rejected, status: sampler.status, problem: sampler.problem, submitted, imageClosed, outcome };
  pipeline.dispose();
  URL.revokeObjectURL(url);
  return log;
}

export interface FailingWorkerLog {
  rejected: string;
  status: string;
  problem: string;
  submitted: number;
  imageClosed: boolean;
  outcome: string;
}

export const WORKER_SCENARIOS = { sampleBothWays, pipelineBothWays, workerLoop, failingWorker };
