/**
 * Float textures and the framebuffers that render into them: the sampler's intermediate
 * storage. Every texture is NEAREST and clamped (32-bit float is not filterable everywhere, and
 * a texture with the default mipmap filter but no mipmaps reads as black). Completeness is
 * checked once per context for each format and number of attachments — it does not depend on the
 * size — never in the frame loop: `checkFramebufferStatus` is a round trip that waits for every
 * command queued before it (at the first submit, the warm-up's pipeline builds: bench/sampling-profile.ts
 * showed the first submit holding the main thread for it), so targets grown later are not checked again.
 */
export type FloatFormat = 'R32F' | 'RG32F' | 'RGBA32F';

export interface RenderTarget {
  readonly framebuffer: WebGLFramebuffer;
  /** One texture per colour attachment, in attachment order. */
  readonly textures: WebGLTexture[];
  readonly width: number;
  readonly height: number;
}

function formatEnums(gl: WebGL2RenderingContext, format: FloatFormat): [internal: number, format: number] {
  if (format === 'R32F') return [gl.R32F, gl.RED];
  if (format === 'RG32F') return [gl.RG32F, gl.RG];
  return [gl.RGBA32F, gl.RGBA];
}

/** A NEAREST, clamped float texture, optionally with initial data (float32, tightly packed). */
export function createFloatTexture(
  gl: WebGL2RenderingContext,
  format: FloatFormat,
  width: number,
  height: number,
  data: Float32Array | null = null,
): WebGLTexture {
  const texture = gl.createTexture();
  if (texture === null) throw new Error('lumbra/gpu: could not create a texture (context lost?)');
  const [internal, pixelFormat] = formatEnums(gl, format);
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, width, height);
  if (data !== null) gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, height, pixelFormat, gl.FLOAT, data);
  return texture;
}

/** Per context, the `format:attachments` combinations already found complete. */
const checkedKinds = new WeakMap<WebGL2RenderingContext, Set<string>>();

/** A framebuffer with `attachments` float textures of one size and format. */
export function createRenderTarget(
  gl: WebGL2RenderingContext,
  format: FloatFormat,
  width: number,
  height: number,
  attachments = 1,
): RenderTarget {
  const framebuffer = gl.createFramebuffer();
  if (framebuffer === null) throw new Error('lumbra/gpu: could not create a framebuffer (context lost?)');
  gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
  const textures: WebGLTexture[] = [];
  const drawBuffers: number[] = [];
  for (let i = 0; i < attachments; i++) {
    const texture = createFloatTexture(gl, format, width, height);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, texture, 0);
    textures.push(texture);
    drawBuffers.push(gl.COLOR_ATTACHMENT0 + i);
  }
  gl.drawBuffers(drawBuffers);
  const kind = `${format}:${attachments}`;
  let checked = checkedKinds.get(gl);
  if (checked === undefined) checkedKinds.set(gl, (checked = new Set()));
  const status = checked.has(kind) ? gl.FRAMEBUFFER_COMPLETE : gl.checkFramebufferStatus(gl.FRAMEBUFFER);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  if (status === gl.FRAMEBUFFER_COMPLETE) checked.add(kind);
  if (status !== gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost()) {
    disposeRenderTarget(gl, { framebuffer, textures, width, height });
    throw new Error(
      `lumbra/gpu: a ${width}×${height} ${format} render target is not complete (status 0x${status.toString(16)}); EXT_color_buffer_float is required`,
    );
  }
  return { framebuffer, textures, width, height };
}

export function disposeRenderTarget(gl: WebGL2RenderingContext, target: RenderTarget | null): void {
  if (target === null) return;
  gl.deleteFramebuffer(target.framebuffer);
  for (const texture of target.textures) gl.deleteTexture(texture);
}
