/**
 * The worker side of `WorkerPatchSampler` (workerSampler.ts): a `PatchSampler` on a WebGL2
 * context of an OffscreenCanvas of its own. Each frame arrives as a transferred `VideoFrame` or
 * `ImageBitmap`, is uploaded with `FrameUploader` (the browser's own path for it), closed, and
 * submitted; the results are polled after each frame and, while frames are in flight, every
 * millisecond (a fence's state changes only between tasks), and posted back as they arrive: one
 * message per read-back (two frames share one), none when nothing came in.
 *
 * The context is the sampler's alone, so its per-frame state setting is not needed here; it is
 * kept (the same sampler as on the page), and costs the worker's thread, not the page's.
 */
import { PatchSampler } from './patchSampler.js';
import type { SampleResult } from './sampleResult.js';
import { createSamplerFrame, FrameUploader } from './samplerFrame.js';
import type { SamplerWorkerReply, SamplerWorkerRequest } from './samplerWorkerMessages.js';

/** The worker's global (the project's tsconfig has the DOM's types, not the WebWorker ones). */
const scope = self as unknown as {
  postMessage(message: SamplerWorkerReply): void;
  onmessage: ((event: MessageEvent<SamplerWorkerRequest>) => void) | null;
  close(): void;
};
let sampler: PatchSampler | null = null;
let uploader: FrameUploader | null = null;
let generation = 0;
/** Frame messages received. Those not in the sampler's flight are answered (page: posted − answered in flight). */
let framesReceived = 0;
let lastAnswered = 0;
let pollTimer: ReturnType<typeof setTimeout> | null = null;
const frame = createSamplerFrame();
const results: SampleResult[] = [];
const collect = (result: SampleResult): void => {
  results.push(result);
};

function post(reply: SamplerWorkerReply): void {
  scope.postMessage(reply);
}

/** Polls, and posts the results delivered and what the page must know (only when there is any). */
function pollAndPost(): void {
  if (sampler === null) return;
  results.length = 0;
  sampler.poll(collect);
  // Delivered, refused, overwritten, dropped with old patches or a lost context: all answered.
  const framesAnswered = framesReceived - sampler.framesInFlight;
  if (framesAnswered !== lastAnswered || results.length > 0) {
    lastAnswered = framesAnswered;
    // Structured clone at post time: the sampler may reuse the objects afterwards.
    post({
      type: 'state',
      framesAnswered,
      waitedResults: sampler.waitedResults,
      droppedResults: sampler.droppedResults,
      generation,
      results,
    });
  }
  results.length = 0;
  schedulePoll();
}

function schedulePoll(): void {
  if (pollTimer !== null || sampler === null || sampler.framesInFlight === 0) return;
  pollTimer = setTimeout(() => {
    pollTimer = null;
    pollAndPost();
  }, 1);
}

function errorMessage(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

function init(options: Extract<SamplerWorkerRequest, { type: 'init' }>['options']): void {
  if (typeof OffscreenCanvas === 'undefined')
    throw new Error('this browser has no OffscreenCanvas in workers: sample on the page instead');
  const canvas = new OffscreenCanvas(1, 1);
  const gl = canvas.getContext('webgl2', { antialias: false, depth: false, stencil: false });
  if (gl === null) throw new Error('no WebGL2 context in the worker: sample on the page instead');
  sampler = new PatchSampler(gl, options);
  uploader = new FrameUploader(gl);
  sampler.addEventListener('contextlost', () => {
    post({ type: 'contextlost' });
    pollAndPost(); // the frames in flight are lost with the context: answered
  });
  sampler.addEventListener('contextrestored', () => post({ type: 'contextrestored' }));
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  post({
    type: 'ready',
    renderer: String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER)),
  });
}

function takeFrame(m: Extract<SamplerWorkerRequest, { type: 'frame' }>): void {
  framesReceived++;
  try {
    // A frame for patches that were replaced since, or while the context is lost: refused.
    if (sampler === null || uploader === null || m.generation !== generation || !sampler.isReady) return;
    uploader.upload(m.image, m.width, m.height, frame);
    if (frame.texture === null) return;
    frame.encoding = m.encoding;
    frame.bottomUp = m.bottomUp;
    if (m.clipThresholdLinear === undefined) delete frame.clipThresholdLinear;
    else frame.clipThresholdLinear = m.clipThresholdLinear;
    frame.camera = m.camera;
    frame.timeUtcMs = m.timeUtcMs;
    frame.tag = m.tag;
    sampler.submit(frame);
  } finally {
    // The upload has copied it: free the decoder's or camera's buffer at once.
    m.image.close();
  }
}

scope.onmessage = (event: MessageEvent<SamplerWorkerRequest>): void => {
  const m = event.data;
  try {
    switch (m.type) {
      case 'init':
        init(m.options);
        return;
      case 'patches':
        generation = m.generation;
        sampler?.setPatches(m.patches);
        pollAndPost(); // the frames in flight were dropped with the old patches: answered
        return;
      case 'world-offset':
        sampler?.setWorldPatchOffset(m.index, m.offsetWorld);
        return;
      case 'sky-visibility':
        sampler?.setPatchSkyVisibility(m.index, m.skyVisibility);
        return;
      case 'frame':
        takeFrame(m);
        pollAndPost();
        return;
      case 'dispose':
        if (pollTimer !== null) clearTimeout(pollTimer);
        pollTimer = null;
        uploader?.dispose();
        sampler?.dispose();
        uploader = null;
        sampler = null;
        scope.close();
        return;
    }
  } catch (error) {
    post({ type: 'error', message: errorMessage(error) });
    // A frame that failed is not in flight: answered, so the page waits for nothing.
    if (m.type === 'frame') pollAndPost();
  }
};
