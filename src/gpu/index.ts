/**
 * lumbra/gpu: live estimation in the browser. The WebGL2 patch sampler (the CPU's patch
 * statistics and the frame's mean luminance, on the GPU, read back without stalling), camera-mode
 * template tracking, and the pipeline that feeds the estimator, the temporal filter and a
 * `DaylightRig`. Raw WebGL2: no three.js import (the rig is reached through one interface).
 *
 * Every name here is exported on purpose and recorded in etc/api/lumbra-gpu.api.md (`npm run api`).
 * The GPU layout, shaders and readback machinery are internal.
 */

// The pipeline: frames in, filtered daylight out (every export of its module is public).
export * from './daylightPipeline.js';

// The sampler the pipeline drives, for callers that want the measurements themselves.
export {
  DEFAULT_PATCH_SAMPLER_OPTIONS,
  PatchSampler,
  type PatchSamplerOptions,
  type SamplerEventMap,
} from './patchSampler.js';
export {
  PATCH_VISIBILITY_REASONS,
  visibilityIsMeasurement,
  type ImageSamplerPatch,
  type PatchVisibility,
  type SamplerPatch,
  type SamplerPatchBase,
  type WorldSamplerPatch,
} from './samplerPatch.js';
export type { PatchResult, SampleResult } from './sampleResult.js';

// The same sampler in a worker (OffscreenCanvas WebGL2): the page only hands over VideoFrames.
export {
  WorkerPatchSampler,
  type WorkerFrameImage,
  type WorkerPatchSamplerOptions,
  type WorkerSamplerStatus,
} from './workerSampler.js';
export { MAX_PATCHES } from './gpuLayout.js';
export { REQUIRED_EXTENSIONS, missingExtensions } from './samplerGpu.js';

// Frames and cameras.
export {
  FrameUploader,
  createSamplerFrame,
  type ElementSource,
  type FrameEncoding,
  type SamplerFrame,
} from './samplerFrame.js';
export {
  VideoFrameSource,
  WorkerVideoSource,
  intrinsicsFromProjection,
  type FrameSource,
} from './frameSource.js';
export { PresentedFrames } from './presentedFrames.js';
export type { SamplerCamera } from './patchFootprint.js';

// The events of the sampler and the pipeline.
export { TypedEventEmitter, type Listener, type TypedEvent } from './typedEvents.js';
