/**
 * Scenarios for test/gpu/*.test.ts, run in the page (real WebGL2 on SwiftShader, no mocks). Each
 * builds its own context, runs the sampler or the pipeline, frees everything and returns plain
 * data; the tests compute the expected values in Node with lumbra's CPU path and compare.
 */
import { PatchSampler, type PatchSamplerOptions } from '../../../src/gpu/patchSampler.js';
import { createSamplerFrame, FrameUploader } from '../../../src/gpu/samplerFrame.js';
import type { SamplerPatch } from '../../../src/gpu/samplerPatch.js';
import type { SampleResult } from '../../../src/gpu/sampleResult.js';
import type { SamplerCamera } from '../../../src/gpu/patchFootprint.js';
import { EXPOSURE_SCENARIOS } from './exposureScenes.js';
import { FRAME_PATH_SCENARIOS } from './framePathScenes.js';
import { PIPELINE_SCENARIOS } from './pipelineScenes.js';
import { WORKER_SCENARIOS } from './workerScenes.js';
import { PRESENTED_FRAMES_SCENARIOS } from './presentedFramesScenes.js';
import {
  bytesFromBase64,
  copyResult,
  countGlObjects,
  createContext,
  destroyContext,
  glErrors,
  nextFrame,
  publishScenarios,
  reportPageError,
} from './gpuPageTools.js';

export interface FrameArgs {
  width: number;
  height: number;
  /** RGBA8 sRGB, rows top-down, base64. */
  pixels: string;
  camera: SamplerCamera | null;
}

export interface SampleFramesArgs {
  frames: FrameArgs[];
  patches: SamplerPatch[];
  options?: Partial<PatchSamplerOptions>;
  /** World patches moved (`setWorldPatchOffset`) just before frame `beforeFrame` is submitted. */
  offsets?: { beforeFrame: number; index: number; offsetWorld: [number, number, number] }[];
}

export interface SampleFramesResult {
  results: SampleResult[];
  glErrors: number[];
  /** GL objects alive after dispose (the sampler's and the uploader's): expected 0. */
  objectsAfterDispose: number;
  objectsWhileRunning: number;
  droppedResults: number;
}

/** Polls once per animation frame until `done` (at most 10 s: the GPU here is a CPU). */
async function drain(
  sampler: PatchSampler,
  done: () => boolean,
  collect: (r: SampleResult) => void,
): Promise<void> {
  const start = performance.now();
  while (!done() && performance.now() - start < 10_000) {
    await nextFrame();
    sampler.poll(collect);
  }
}

async function sampleFrames(args: SampleFramesArgs): Promise<SampleFramesResult> {
  const { canvas, gl } = createContext();
  const alive = countGlObjects(gl);
  const sampler = new PatchSampler(gl, args.options);
  const uploader = new FrameUploader(gl);
  const frame = createSamplerFrame();
  const results: SampleResult[] = [];
  try {
    sampler.setPatches(args.patches);
    const collect = (r: SampleResult): void => void results.push(copyResult(r));
    for (const [i, f] of args.frames.entries()) {
      for (const o of args.offsets ?? [])
        if (o.beforeFrame === i) sampler.setWorldPatchOffset(o.index, o.offsetWorld);
      uploader.uploadPixels(bytesFromBase64(f.pixels), f.width, f.height, frame);
      frame.camera = f.camera;
      frame.tag = results.length;
      sampler.submit(frame);
      await nextFrame();
      sampler.poll(collect);
    }
    await drain(sampler, () => results.length >= args.frames.length, collect);
    const errors = glErrors(gl);
    const running = alive();
    sampler.dispose();
    uploader.dispose();
    return {
      results,
      glErrors: errors,
      objectsAfterDispose: alive(),
      objectsWhileRunning: running,
      droppedResults: sampler.droppedResults,
    };
  } finally {
    sampler.dispose();
    destroyContext(canvas, gl);
  }
}

try {
  publishScenarios({
    sampleFrames,
    ...PIPELINE_SCENARIOS,
    ...EXPOSURE_SCENARIOS,
    ...FRAME_PATH_SCENARIOS,
    ...WORKER_SCENARIOS,
    ...PRESENTED_FRAMES_SCENARIOS,
  });
} catch (error) {
  reportPageError(error);
}
