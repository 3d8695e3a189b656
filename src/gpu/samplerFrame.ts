/**
 * The frame handed to the sampler: a texture and how to read it. Three kinds of source:
 *
 * - WebXR raw camera access: `XRWebGLBinding.getCameraImage(view.camera)` gives an opaque texture
 *   in the session's context, valid only inside the XR frame callback: pass it as `texture`,
 *   sRGB-encoded, with `bottomUp: true` (GL's row order; check on your device).
 * - An `HTMLVideoElement`, canvas, `ImageBitmap` or `ImageData`: `FrameUploader.upload` copies it
 *   into a texture the uploader owns (rows top-down).
 * - A recording's frame decoded to 8-bit sRGB RGBA: `FrameUploader.uploadPixels`.
 *
 * The object is meant to be reused from frame to frame (no allocation per frame): set its fields
 * and submit it.
 */
import { UNIT } from './gpuLayout.js';
import type { PinholeCamera } from '../geometry/camera.js';

export type FrameEncoding = 'srgb' | 'linear';

export interface SamplerFrame {
  texture: WebGLTexture | null;
  /** The image's size, pixels (the texture may be larger: only this part is read). */
  width: number;
  height: number;
  /**
   * `srgb`: 8-bit sRGB-encoded values (decoded exactly per pixel; their code step sets a floor
   * on the robust σ, as `linearImageFromSrgb8`'s quantisation does on the CPU); `linear`: linear
   * values (a float texture, or an SRGB8_ALPHA8 texture the GPU decodes), no code step assumed.
   */
  encoding: FrameEncoding;
  /** True when texel row 0 is the bottom of the image (GL order; WebXR camera images). */
  bottomUp: boolean;
  /** A channel at or above this linear value is clipped. Default: sRGB 0.98 decoded, or 0.98 for linear. */
  clipThresholdLinear?: number;
  /** This frame's camera (world patches need one; image patches do not). */
  camera: PinholeCamera | null;
  /**
   * When the frame was taken: UTC, ms since the Unix epoch (`Date.now()`, a recording frame's
   * `time_utc`), not an animation-frame time: the pipeline computes the sun for it. Returned with
   * the result.
   */
  timeUtcMs: number;
  /** The caller's label for the frame (a recording frame's index, a counter), returned with the result; −1: none. */
  tag: number;
  /**
   * For a pipeline that samples in a worker (DaylightPipeline `workerSampler`): the frame's
   * pixels, e.g. `new VideoFrame(video)`, handed over (transferred or closed) by processFrame.
   */
  image?: VideoFrame | ImageBitmap | null;
}

export function createSamplerFrame(): SamplerFrame {
  return {
    texture: null,
    width: 0,
    height: 0,
    encoding: 'srgb',
    bottomUp: false,
    camera: null,
    timeUtcMs: 0,
    tag: -1,
  };
}

export type ElementSource = TexImageSource;

/**
 * Owns one RGBA8 texture and fills it from DOM sources or pixel arrays. After a context loss the
 * texture is gone; the next upload after the restore makes a new one.
 */
export class FrameUploader {
  private gl: WebGL2RenderingContext;
  private texture: WebGLTexture | null = null;
  private width = 0;
  private height = 0;
  private readonly onLost = (): void => this.abandon();

  constructor(gl: WebGL2RenderingContext) {
    this.gl = gl;
    gl.canvas.addEventListener('webglcontextlost', this.onLost);
  }

  /** The texture (null before the first upload or after a context loss). */
  get currentTexture(): WebGLTexture | null {
    return this.texture;
  }

  /**
   * Uploads a video frame, canvas, bitmap or ImageData and points `frame` at it. While the
   * context is lost it uploads nothing and sets `frame.texture` to null.
   */
  upload(source: ElementSource, width: number, height: number, frame: SamplerFrame): SamplerFrame {
    if (this.gl.isContextLost()) return this.lost(frame);
    const gl = this.begin(width, height);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, gl.RGBA, gl.UNSIGNED_BYTE, source);
    return this.finish(frame);
  }

  /** Uploads 8-bit sRGB RGBA pixels, rows top-down (e.g. a decoded PNG or JPEG); as `upload` while lost. */
  uploadPixels(
    pixels: Uint8Array | Uint8ClampedArray,
    width: number,
    height: number,
    frame: SamplerFrame,
  ): SamplerFrame {
    if (pixels.length < width * height * 4)
      throw new RangeError(`uploadPixels: ${pixels.length} bytes is less than ${width}×${height}×4`);
    if (this.gl.isContextLost()) return this.lost(frame);
    const gl = this.begin(width, height);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    return this.finish(frame);
  }

  /** Drops the texture without GL calls (after a context loss); the next upload makes a new one. */
  abandon(): void {
    this.texture = null;
    this.width = this.height = 0;
  }

  dispose(): void {
    this.gl.canvas.removeEventListener('webglcontextlost', this.onLost);
    if (this.texture !== null && !this.gl.isContextLost()) this.gl.deleteTexture(this.texture);
    this.abandon();
  }

  private begin(width: number, height: number): WebGL2RenderingContext {
    const gl = this.gl;
    if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0) {
      throw new RangeError(`frame size must be positive integers, got ${width}×${height}`);
    }
    if (this.texture === null || width !== this.width || height !== this.height) {
      // A new size is a new texture (immutable storage); the same size reuses it.
      if (this.texture !== null) gl.deleteTexture(this.texture);
      const texture = gl.createTexture();
      if (texture === null) throw new Error('lumbra/gpu: could not create the frame texture (context lost?)');
      // The sampler's frame unit: binding here disturbs none of the sampler's other units.
      gl.activeTexture(gl.TEXTURE0 + UNIT.frame);
      gl.bindTexture(gl.TEXTURE_2D, texture);
      // The sampler reads texels exactly (texelFetch ignores filtering); a renderer that draws
      // the same texture (the app's picture) gets smooth scaling.
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, width, height);
      this.texture = texture;
      this.width = width;
      this.height = height;
    }
    gl.activeTexture(gl.TEXTURE0 + UNIT.frame);
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    // Another renderer on this context may have left these set; pixels must arrive unaltered.
    gl.bindBuffer(gl.PIXEL_UNPACK_BUFFER, null);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.pixelStorei(gl.UNPACK_ROW_LENGTH, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_ROWS, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, 0);
    return gl;
  }

  private lost(frame: SamplerFrame): SamplerFrame {
    this.abandon();
    frame.texture = null;
    return frame;
  }

  private finish(frame: SamplerFrame): SamplerFrame {
    frame.texture = this.texture;
    frame.width = this.width;
    frame.height = this.height;
    frame.encoding = 'srgb';
    frame.bottomUp = false;
    return frame;
  }
}
