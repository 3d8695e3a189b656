/**
 * Where the pipeline's frames come from when it runs its own loop (`DaylightPipeline.start`):
 * each animation frame it asks its source for the frame to sample, or null to skip one.
 *
 * - `VideoFrameSource`: camera mode (`getUserMedia` video, no pose), uploading the video frame.
 * - WebXR: build the `SamplerFrame` yourself in the session's frame loop from
 *   `XRWebGLBinding.getCameraImage(view.camera)` (a texture, valid only inside that callback),
 *   `view.transform.matrix` (world_from_camera) and `intrinsicsFromProjection(view.projectionMatrix,
 *   camera.width, camera.height)` — docs/live-estimation.md shows it.
 *
 * Time stamps are UTC milliseconds (`Date.now()`), because the sun's position depends on them.
 */
import type { CameraIntrinsics } from '../recording/manifest.js';
import type { PinholeCamera } from '../geometry/camera.js';
import { PresentedFrames } from './presentedFrames.js';
import { createSamplerFrame, FrameUploader, type SamplerFrame } from './samplerFrame.js';

export interface FrameSource {
  /**
   * The frame to sample now (a reused object), or null when there is none yet. `animationTimeMs`
   * is the scheduler's `requestAnimationFrame` time (not UTC: set the frame's `timeUtcMs` yourself).
   */
  nextFrame(animationTimeMs: number, xrFrame?: unknown): SamplerFrame | null;
  /** Frees what the source owns (the pipeline calls it from its own dispose). */
  dispose?(): void;
}

/**
 * A playing `HTMLVideoElement` (camera mode), uploaded into a texture (texSubImage2D of the
 * element: the browser's own path, a GPU copy where its frames are on the GPU) only when there is
 * a new frame (PresentedFrames: `requestVideoFrameCallback`, a 30 fps camera under a 60 Hz loop is
 * uploaded 30 times a second, not 60; without it, when `currentTime` moved). The
 * pipeline asks only for frames it will sample (`wantsFrame`), so a frame it would leave out is
 * not uploaded either.
 */
export class VideoFrameSource implements FrameSource {
  private readonly uploader: FrameUploader;
  private readonly frame = createSamplerFrame();
  private readonly presented: PresentedFrames;

  /** `camera`: a fixed pose and intrinsics, if the patches are in world coordinates (tests, tripods). */
  constructor(
    gl: WebGL2RenderingContext,
    readonly video: HTMLVideoElement,
    camera: PinholeCamera | null = null,
  ) {
    this.uploader = new FrameUploader(gl);
    this.frame.camera = camera;
    this.presented = new PresentedFrames(video);
  }

  nextFrame(): SamplerFrame | null {
    const video = this.video;
    if (!this.presented.takeNew()) return null;
    this.uploader.upload(video, video.videoWidth, video.videoHeight, this.frame);
    this.frame.timeUtcMs = Date.now();
    return this.frame;
  }

  dispose(): void {
    this.presented.dispose();
    this.uploader.dispose();
  }
}

/**
 * A playing `HTMLVideoElement` for a pipeline that samples in a worker (DaylightPipeline
 * `workerSampler`): each frame the video presented (PresentedFrames), asked for only when the
 * pipeline wants one, as `frame.image = new VideoFrame(video)` — a reference to the decoder's or
 * camera's buffer, no upload and no pixel copy on the page; the pipeline transfers it to the
 * worker, which uploads and closes it.
 *
 *   const pipeline = new DaylightPipeline({ workerSampler: new WorkerPatchSampler(), source: new WorkerVideoSource(video), patches, sunDirectionWorld });
 *   pipeline.start();
 */
export class WorkerVideoSource implements FrameSource {
  private readonly frame = createSamplerFrame();
  private readonly presented: PresentedFrames;

  /** `camera`: a fixed pose and intrinsics, if the patches are in world coordinates. */
  constructor(
    readonly video: HTMLVideoElement,
    camera: PinholeCamera | null = null,
  ) {
    this.frame.camera = camera;
    this.presented = new PresentedFrames(video);
  }

  nextFrame(): SamplerFrame | null {
    if (!this.presented.takeNew()) return null;
    const video = this.video;
    const frame = this.frame;
    // Not taken since (a pipeline always takes or closes it): not left open.
    frame.image?.close();
    frame.image = new VideoFrame(video, { timestamp: Math.round(video.currentTime * 1e6) });
    frame.width = video.videoWidth;
    frame.height = video.videoHeight;
    frame.encoding = 'srgb';
    frame.bottomUp = false;
    frame.timeUtcMs = Date.now();
    return frame;
  }

  dispose(): void {
    this.presented.dispose();
    this.frame.image?.close();
    this.frame.image = null;
  }
}

/**
 * Pinhole intrinsics (pixels) of an OpenGL/WebXR projection matrix (column-major 4×4) for an
 * image of width × height: clip x = P[0]·x + P[8]·z, so u = (x_ndc + 1)·w/2 gives
 * fx = P[0]·w/2 and cx = (1 − P[8])·w/2; v runs down, so fy = P[5]·h/2 and cy = (1 + P[9])·h/2.
 */
export function intrinsicsFromProjection(
  projection: ArrayLike<number>,
  width: number,
  height: number,
  target?: CameraIntrinsics,
): CameraIntrinsics {
  const k = target ?? { fx: 0, fy: 0, cx: 0, cy: 0, width, height };
  k.fx = (projection[0]! * width) / 2;
  k.fy = (projection[5]! * height) / 2;
  k.cx = ((1 - projection[8]!) * width) / 2;
  k.cy = ((1 + projection[9]!) * height) / 2;
  k.width = width;
  k.height = height;
  return k;
}
