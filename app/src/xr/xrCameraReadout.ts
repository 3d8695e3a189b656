/**
 * Reads a WebXR camera image (a texture valid only inside its XR frame's callback) back to the
 * page as top-down 8-bit pixels, for the recorder's encoder and Auto's proposer (both take an
 * `ImageBitmapSource`). The texture is attached to a read framebuffer and blitted, rows flipped
 * (the camera texture is in GL order, row 0 the image's bottom: xrCameraFrame.ts), into this
 * object's own RGBA8 renderbuffer, then read with one `readPixels` into a reused buffer and
 * wrapped in a WebCodecs `VideoFrame` (RGBA): no `ImageData` on the page's thread (issue 15) —
 * a VideoFrame is what a worker takes (transferable), and createImageBitmap of it keeps its own
 * reference to the pixels, so this object may close it at the next read.
 *
 * `readPixels` waits for the GPU (a few ms at 10 frames a second, the recorder's cap); a pixel
 * pack buffer read a frame later would not, and is not done yet. Where the browser's camera
 * texture cannot be attached to a framebuffer, `problem` says so and nothing is read.
 */

export class XrCameraReadout {
  /** Why the camera image cannot be read ('' while it can). */
  problem = '';
  private pixels: Uint8Array<ArrayBuffer> | null = null;
  private width = 0;
  private height = 0;
  /** The last frame handed out (closed at the next read or at dispose). */
  private image: VideoFrame | null = null;
  private frameCount = 0;
  private readFramebuffer: WebGLFramebuffer | null = null;
  private drawFramebuffer: WebGLFramebuffer | null = null;
  private renderbuffer: WebGLRenderbuffer | null = null;

  constructor(private readonly gl: WebGL2RenderingContext) {}

  /**
   * The camera image `texture` (`width` × `height`) as top-down RGBA pixels, or null (see
   * `problem`). The VideoFrame belongs to this object: it is valid until the next call (make
   * your ImageBitmap of it before then; do not close it). Call inside the XR frame's callback.
   */
  read(texture: WebGLTexture, width: number, height: number): VideoFrame | null {
    this.image?.close();
    this.image = null;
    if (this.problem !== '') return null;
    const gl = this.gl;
    const pixels = this.target(width, height);
    // Leave the bindings as found: three.js has the XR layer's framebuffer bound.
    const read = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const draw = gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const pack = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
    const alignment = gl.getParameter(gl.PACK_ALIGNMENT) as number;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.readFramebuffer);
    gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    const status = gl.checkFramebufferStatus(gl.READ_FRAMEBUFFER);
    if (status === gl.FRAMEBUFFER_COMPLETE) {
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.drawFramebuffer);
      // Destination rows swapped (y from height to 0): the image's top row lands in row 0.
      gl.blitFramebuffer(0, 0, width, height, 0, height, width, 0, gl.COLOR_BUFFER_BIT, gl.NEAREST);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.drawFramebuffer);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
      gl.pixelStorei(gl.PACK_ALIGNMENT, 1);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      this.image = new VideoFrame(pixels, {
        format: 'RGBA',
        codedWidth: width,
        codedHeight: height,
        // Microseconds; only an order is needed here.
        timestamp: this.frameCount++,
      });
    } else {
      this.problem = `this browser's camera image cannot be read back (framebuffer status 0x${status.toString(16)}), so it cannot be recorded`;
    }
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.readFramebuffer);
    gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, null, 0);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, read);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, draw);
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, pack);
    gl.pixelStorei(gl.PACK_ALIGNMENT, alignment);
    return this.problem === '' ? this.image : null;
  }

  /** The pixel buffer and the renderbuffer it is read from, made again only when the size changes. */
  private target(width: number, height: number): Uint8Array<ArrayBuffer> {
    if (this.pixels !== null && this.width === width && this.height === height) return this.pixels;
    const gl = this.gl;
    this.readFramebuffer ??= gl.createFramebuffer();
    this.drawFramebuffer ??= gl.createFramebuffer();
    if (this.renderbuffer) gl.deleteRenderbuffer(this.renderbuffer);
    this.renderbuffer = gl.createRenderbuffer();
    const renderbuffer = gl.getParameter(gl.RENDERBUFFER_BINDING) as WebGLRenderbuffer | null;
    const draw = gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.renderbuffer);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.RGBA8, width, height);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.drawFramebuffer);
    gl.framebufferRenderbuffer(gl.DRAW_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, this.renderbuffer);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, draw);
    gl.bindRenderbuffer(gl.RENDERBUFFER, renderbuffer);
    this.pixels = new Uint8Array(width * height * 4);
    this.width = width;
    this.height = height;
    return this.pixels;
  }

  dispose(): void {
    const gl = this.gl;
    gl.deleteFramebuffer(this.readFramebuffer);
    gl.deleteFramebuffer(this.drawFramebuffer);
    gl.deleteRenderbuffer(this.renderbuffer);
    this.readFramebuffer = this.drawFramebuffer = this.renderbuffer = null;
    this.image?.close();
    this.image = null;
    this.pixels = null;
  }
}
