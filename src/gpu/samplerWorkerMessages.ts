/**
 * The messages between `WorkerPatchSampler` (the page) and its worker (samplerWorker.ts). A
 * frame's image is transferred, never copied; results come back as structured clones of the
 * worker sampler's `SampleResult`s, each with the generation of the patches it was measured for.
 */
import type { PinholeCamera } from '../geometry/camera.js';
import type { PatchSamplerOptions } from './patchSampler.js';
import type { SampleResult } from './sampleResult.js';
import type { FrameEncoding } from './samplerFrame.js';
import type { SamplerPatch } from './samplerPatch.js';

/** What the worker can upload: a WebCodecs frame (`new VideoFrame(video)`) or a bitmap. */
export type WorkerFrameImage = VideoFrame | ImageBitmap;

export type SamplerWorkerRequest =
  | { type: 'init'; options: Partial<PatchSamplerOptions> }
  | { type: 'patches'; generation: number; patches: readonly SamplerPatch[] }
  | { type: 'world-offset'; index: number; offsetWorld: [number, number, number] }
  | { type: 'sky-visibility'; index: number; skyVisibility: number }
  | {
      type: 'frame';
      generation: number;
      image: WorkerFrameImage;
      width: number;
      height: number;
      encoding: FrameEncoding;
      bottomUp: boolean;
      clipThresholdLinear: number | undefined;
      camera: PinholeCamera | null;
      timeUtcMs: number;
      tag: number;
    }
  | { type: 'dispose' };

export type SamplerWorkerReply =
  | { type: 'ready'; renderer: string }
  | { type: 'error'; message: string }
  | {
      type: 'state';
      /** Frames whose fate is known: answered by a result, refused, or dropped (samplerWorker.ts). */
      framesAnswered: number;
      waitedResults: number;
      droppedResults: number;
      generation: number;
      results: SampleResult[];
    }
  | { type: 'contextlost' }
  | { type: 'contextrestored' };
