/**
 * The sampler's GPU side: its programs, textures and framebuffers, and the passes of one frame.
 * One owner: everything here is created by the constructor (or grown by `ensureCapacity`) and
 * freed by `dispose()`. After a context loss the object is dropped without GL calls and a new one
 * is built on restore (patchSampler.ts).
 *
 * A frame, in order (one draw each; nothing read back until the last):
 *  1 gather          frame → atlas of patch pixels (linear RGB + state)
 *  2 block sums      atlas → 16×8 block sums: Σ RGB, n, clipped, in patch, min and max Y
 *  3 patch moments   blocks → per patch: plain mean, n, min and max Y
 *  4–13 median       4 levels of (block counts below 15 thresholds, per-patch select), then
 *                    the mean inside the last interval (shaders/rankSearchShaders.ts)
 * 14–23 MAD          the same on |Y − median| → σ and the inlier limit
 * 24 robust blocks   atlas → block sums of the inliers (relative to the plain mean)
 * 25 frame tiles     frame → 32×32 tile sums of Y (two targets in turn: this frame's and the last)
 * 26 pack            everything → one row of RGBA32F (row 0 or 1: two frames share a read-back),
 *                    the exposure change from the last frame's tiles included
 * and, when asked, the read-back of one or both rows into a pixel buffer (readbackRing.ts).
 */
import { SRGB8_TO_LINEAR } from '../radiometry/srgb.js';
import {
  ATLAS_WIDTH,
  BLOCK_HEIGHT,
  BLOCKS_PER_ROW,
  FRAME_TILE,
  MAX_PATCHES,
  PACK_TEXELS_PER_PATCH,
  PACK_WIDTH,
  PARAM_TEXTURE_WIDTH,
  LAYOUT_DEFINES,
  SEARCH_LEVELS,
  UNIT,
} from './gpuLayout.js';
import {
  createFloatTexture,
  createRenderTarget,
  disposeRenderTarget,
  type RenderTarget,
} from './gpuTargets.js';
import { ReadbackRing } from './readbackRing.js';
import { ShaderProgram, type ShaderSource } from './shaderProgram.js';
import { BLOCK_SUM_SHADER, ROBUST_BLOCK_SUM_SHADER } from './shaders/blockSumShader.js';
import { FRAME_TILES_SHADER } from './shaders/frameTilesShader.js';
import { GATHER_SHADER } from './shaders/gatherShader.js';
import { PACK_SHADER } from './shaders/packShader.js';
import { PATCH_MOMENTS_SHADER } from './shaders/patchMomentsShader.js';
import {
  MAD_SEARCH_SHADERS,
  MEDIAN_SEARCH_SHADERS,
  type RankSearchShaders,
} from './shaders/rankSearchShaders.js';

/** The extension the sampler cannot work without: float render targets. */
export const REQUIRED_EXTENSIONS = Object.freeze(['EXT_color_buffer_float'] as const);

/** Which required extensions `gl` lacks (enabling the ones it has). */
export function missingExtensions(gl: WebGL2RenderingContext): string[] {
  return REQUIRED_EXTENSIONS.filter((name) => gl.getExtension(name) === null);
}

// The per-patch passes draw with the block viewport (rankSearch): it must cover every patch.
if (BLOCKS_PER_ROW < MAX_PATCHES) throw new Error('lumbra/gpu: BLOCKS_PER_ROW must be ≥ MAX_PATCHES');

/** Read-back slots: enough for two read-backs in flight while the next one is issued. */
export const READBACK_SLOTS = 3;
/** Rows of the pack target: the results of two frames, read back together. */
export const PACK_ROWS = 2;
const INITIAL_ATLAS_ROWS = 256;
const INITIAL_PARAM_ROWS = 4;

/** The compiled programs of one rank search (median or MAD). */
interface RankSearch {
  countFirst: ShaderProgram;
  count: ShaderProgram;
  selectFirst: ShaderProgram;
  select: ShaderProgram;
  value: ShaderProgram;
  result: ShaderProgram;
}

export interface FramePassInput {
  frameTexture: WebGLTexture;
  patchCount: number;
  /** Atlas rows in use (a multiple of BLOCK_HEIGHT). */
  atlasRowsUsed: number;
  frameWidth: number;
  frameHeight: number;
  /** Texels of the parameter texture in use. */
  paramTexels: number;
  /** The tracker's state texture (camera mode), bound for the gather and pack passes. */
  trackState: WebGLTexture | null;
}

export class SamplerGpu {
  readonly gl: WebGL2RenderingContext;
  /** Parameter texels, filled by the sampler each frame (layout: gpuLayout.ts). */
  paramData: Float32Array;
  readonly readback: ReadbackRing;
  private paramRows: number;
  private params: WebGLTexture;
  private readonly lut: WebGLTexture;
  private readonly vao: WebGLVertexArrayObject;
  private readonly programs: ShaderProgram[] = [];
  private readonly gather: ShaderProgram;
  private readonly blockSum: ShaderProgram;
  private readonly robustBlockSum: ShaderProgram;
  private readonly moments: ShaderProgram;
  private readonly medianSearch: RankSearch;
  private readonly madSearch: RankSearch;
  private readonly frameTilesProgram: ShaderProgram;
  private readonly pack: ShaderProgram;
  private atlasRows = 0;
  private readonly maxRows: number;
  /** The viewport last set in this frame (consecutive passes often share one). */
  private viewportWidth = -1;
  private viewportHeight = -1;
  private atlas: RenderTarget | null = null;
  private blockA: RenderTarget | null = null;
  private blockB: RenderTarget | null = null;
  private blockC: RenderTarget | null = null;
  private blockValue: RenderTarget | null = null;
  /** This frame's tiles and the previous submit's, swapped each frame (exposureChangeGlsl.ts). */
  private frameTiles: RenderTarget | null = null;
  private previousFrameTiles: RenderTarget | null = null;
  private readonly momentsA: RenderTarget;
  private readonly search: [RenderTarget, RenderTarget];
  private readonly center: RenderTarget;
  private readonly scale: RenderTarget;
  private readonly packTarget: RenderTarget;

  constructor(gl: WebGL2RenderingContext, robustClipSigmas: number) {
    this.gl = gl;
    const missing = missingExtensions(gl);
    if (missing.length > 0) throw new Error(`lumbra/gpu: this WebGL2 context lacks ${missing.join(' and ')}`);
    const vao = gl.createVertexArray();
    if (vao === null) throw new Error('lumbra/gpu: could not create a vertex array (context lost?)');
    this.vao = vao;
    const make = (source: ShaderSource): ShaderProgram => {
      const program = new ShaderProgram(gl, source, LAYOUT_DEFINES);
      this.programs.push(program);
      return program;
    };
    this.gather = make(GATHER_SHADER);
    this.blockSum = make(BLOCK_SUM_SHADER);
    this.robustBlockSum = make(ROBUST_BLOCK_SUM_SHADER);
    this.moments = make(PATCH_MOMENTS_SHADER);
    const search = (shaders: RankSearchShaders): RankSearch => ({
      countFirst: make(shaders.countFirst),
      count: make(shaders.count),
      selectFirst: make(shaders.selectFirst),
      select: make(shaders.select),
      value: make(shaders.value),
      result: make(shaders.result),
    });
    this.medianSearch = search(MEDIAN_SEARCH_SHADERS);
    this.madSearch = search(MAD_SEARCH_SHADERS);
    this.madSearch.result.set('uRobustClipSigmas', robustClipSigmas);
    this.frameTilesProgram = make(FRAME_TILES_SHADER);
    this.pack = make(PACK_SHADER);
    const maxTextureSize = gl.getParameter(gl.MAX_TEXTURE_SIZE) as number;
    this.maxRows = maxTextureSize - (maxTextureSize % BLOCK_HEIGHT);
    this.paramRows = INITIAL_PARAM_ROWS;
    this.paramData = new Float32Array(PARAM_TEXTURE_WIDTH * this.paramRows * 4);
    this.params = createFloatTexture(gl, 'RGBA32F', PARAM_TEXTURE_WIDTH, this.paramRows);
    this.lut = createFloatTexture(gl, 'R32F', 256, 1, Float32Array.from(SRGB8_TO_LINEAR));
    this.momentsA = createRenderTarget(gl, 'RGBA32F', MAX_PATCHES, 1, 2);
    this.search = [
      createRenderTarget(gl, 'RGBA32F', MAX_PATCHES, 1),
      createRenderTarget(gl, 'RGBA32F', MAX_PATCHES, 1),
    ];
    this.center = createRenderTarget(gl, 'RGBA32F', MAX_PATCHES, 1);
    this.scale = createRenderTarget(gl, 'RGBA32F', MAX_PATCHES, 1);
    this.packTarget = createRenderTarget(gl, 'RGBA32F', PACK_WIDTH, PACK_ROWS);
    this.readback = new ReadbackRing(gl, READBACK_SLOTS, PACK_WIDTH * PACK_ROWS * 4);
    this.ensureCapacity(INITIAL_ATLAS_ROWS, PARAM_TEXTURE_WIDTH, 1, 1);
    this.warmUp();
  }

  /**
   * Runs every pass once on nothing (one patch with an empty box, a 1 × 1 "frame", no read-back):
   * a driver that builds a program's pipeline at its first draw (ANGLE on Vulkan; SwiftShader
   * compiles the shaders to machine code then) does it now, while the page is still starting,
   * not in the first frame the page wants measured (bench/sampling-startup.bench.ts).
   */
  private warmUp(): void {
    const input: FramePassInput = {
      frameTexture: this.lut,
      patchCount: 1,
      atlasRowsUsed: BLOCK_HEIGHT,
      frameWidth: 1,
      frameHeight: 1,
      paramTexels: PARAM_TEXTURE_WIDTH,
      trackState: null,
    };
    this.beginFrame(input);
    this.runFrame(input, 0);
    this.gl.flush();
  }

  /** Atlas rows available. */
  get atlasCapacityRows(): number {
    return this.atlasRows;
  }

  /** Rows the atlas can grow to on this device. */
  get maxAtlasRows(): number {
    return this.maxRows;
  }

  /**
   * Grows (never shrinks) what depends on the patches' and the frame's sizes. Allocates only when
   * something grows: once or twice per session, not per frame.
   */
  ensureCapacity(atlasRows: number, paramTexels: number, frameWidth: number, frameHeight: number): void {
    const gl = this.gl;
    if (atlasRows > this.atlasRows) {
      let rows = Math.max(this.atlasRows, INITIAL_ATLAS_ROWS);
      while (rows < atlasRows) rows *= 2;
      rows = Math.min(rows, this.maxAtlasRows);
      disposeRenderTarget(gl, this.atlas);
      disposeRenderTarget(gl, this.blockA);
      disposeRenderTarget(gl, this.blockB);
      disposeRenderTarget(gl, this.blockC);
      disposeRenderTarget(gl, this.blockValue);
      this.atlas = createRenderTarget(gl, 'RGBA32F', ATLAS_WIDTH, rows);
      this.blockA = createRenderTarget(gl, 'RGBA32F', BLOCKS_PER_ROW, rows / BLOCK_HEIGHT, 2);
      this.blockB = createRenderTarget(gl, 'RGBA32F', BLOCKS_PER_ROW, rows / BLOCK_HEIGHT, 2);
      this.blockC = createRenderTarget(gl, 'RGBA32F', BLOCKS_PER_ROW, rows / BLOCK_HEIGHT, 4);
      this.blockValue = createRenderTarget(gl, 'RGBA32F', BLOCKS_PER_ROW, rows / BLOCK_HEIGHT);
      this.atlasRows = rows;
    }
    const paramRows = Math.ceil(paramTexels / PARAM_TEXTURE_WIDTH);
    if (paramRows > this.paramRows) {
      gl.deleteTexture(this.params);
      this.paramRows = paramRows;
      this.params = createFloatTexture(gl, 'RGBA32F', PARAM_TEXTURE_WIDTH, paramRows);
      const data = new Float32Array(PARAM_TEXTURE_WIDTH * paramRows * 4);
      data.set(this.paramData);
      this.paramData = data;
    }
    const tilesX = Math.ceil(frameWidth / FRAME_TILE),
      tilesY = Math.ceil(frameHeight / FRAME_TILE);
    if (this.frameTiles === null || tilesX > this.frameTiles.width || tilesY > this.frameTiles.height) {
      const width = Math.max(tilesX, this.frameTiles?.width ?? 1),
        height = Math.max(tilesY, this.frameTiles?.height ?? 1);
      disposeRenderTarget(gl, this.frameTiles);
      disposeRenderTarget(gl, this.previousFrameTiles);
      // Both new (zeros): the next frame's exposure change is unknown, not a ratio to nothing.
      this.frameTiles = createRenderTarget(gl, 'RGBA32F', width, height);
      this.previousFrameTiles = createRenderTarget(gl, 'RGBA32F', width, height);
    }
  }

  /**
   * Binds every texture unit and resets the state the passes rely on, every frame: another
   * renderer (three.js) may draw with this context. (Binding once instead saved nothing
   * measurable: bench/sampling.bench.ts, 0.33 vs 0.32 ms a frame.)
   */
  private bindState(frameTexture: WebGLTexture, trackState: WebGLTexture | null): void {
    const gl = this.gl;
    gl.bindVertexArray(this.vao);
    gl.disable(gl.BLEND);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.STENCIL_TEST);
    gl.disable(gl.SCISSOR_TEST);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.RASTERIZER_DISCARD);
    gl.disable(gl.SAMPLE_ALPHA_TO_COVERAGE);
    gl.disable(gl.SAMPLE_COVERAGE);
    gl.disable(gl.POLYGON_OFFSET_FILL);
    gl.colorMask(true, true, true, true);
    const bind = this.bindUnit;
    bind(UNIT.frame, frameTexture);
    bind(UNIT.srgbLut, this.lut);
    bind(UNIT.atlas, this.atlas!.textures[0]!);
    bind(UNIT.blockA0, this.blockA!.textures[0]!);
    bind(UNIT.blockA1, this.blockA!.textures[1]!);
    bind(UNIT.momentsA0, this.momentsA.textures[0]!);
    bind(UNIT.momentsA1, this.momentsA.textures[1]!);
    bind(UNIT.center, this.center.textures[0]!);
    bind(UNIT.scale, this.scale.textures[0]!);
    bind(UNIT.blockB0, this.blockB!.textures[0]!);
    bind(UNIT.blockB1, this.blockB!.textures[1]!);
    bind(UNIT.frameTiles, this.frameTiles!.textures[0]!);
    bind(UNIT.previousFrameTiles, this.previousFrameTiles!.textures[0]!);
    bind(UNIT.trackState, trackState);
    for (let i = 0; i < 4; i++) bind(UNIT.blockC0 + i, this.blockC!.textures[i]!);
    bind(UNIT.blockValue, this.blockValue!.textures[0]!);
    bind(UNIT.search, null);
    // Last, so the parameter upload below goes to it.
    bind(UNIT.params, this.params);
  }

  private readonly bindUnit = (unit: number, texture: WebGLTexture | null): void => {
    this.gl.activeTexture(this.gl.TEXTURE0 + unit);
    this.gl.bindTexture(this.gl.TEXTURE_2D, texture);
  };

  /** Uploads the parameters (unit `params` must be active and bound: bindState leaves it so). */
  private uploadParams(texels: number): void {
    const gl = this.gl;
    gl.bindBuffer(gl.PIXEL_UNPACK_BUFFER, null);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    // UNPACK_ALIGNMENT is left as found: an RGBA32F row (16 bytes a texel) meets any alignment.
    gl.pixelStorei(gl.UNPACK_ROW_LENGTH, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_ROWS, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, 0);
    // Only the texels in use: the texels past them are never read this frame (a patch's spans
    // are found through its layout texel). One row of ~300 texels for two discs instead of
    // 1024 (16 kB through the command buffer's transfer memory): 50 → 33 µs of main thread a
    // frame, run once a callback (bench/sampling-stages.ts in one run at load 11: the full-row
    // upload against this one).
    const rows = Math.ceil(texels / PARAM_TEXTURE_WIDTH);
    const width = rows === 1 ? texels : PARAM_TEXTURE_WIDTH;
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, rows, gl.RGBA, gl.FLOAT, this.paramData, 0);
  }

  private draw(program: ShaderProgram, target: RenderTarget, width: number, height: number): void {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    this.setViewport(width, height);
    gl.useProgram(program.program);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  private setViewport(width: number, height: number): void {
    if (width === this.viewportWidth && height === this.viewportHeight) return;
    this.gl.viewport(0, 0, width, height);
    this.viewportWidth = width;
    this.viewportHeight = height;
  }

  /**
   * One rank search: SEARCH_LEVELS levels of block counts and per-patch selection, the search
   * interval ping-ponging between two textures on the `search` unit (the active unit throughout
   * runFrame, so one bindTexture a level), then the value. Per-patch passes draw with the block
   * passes' viewport (one viewport call for all): their targets are MAX_PATCHES × 1, so the
   * fragments outside them are clipped, and those of patches ≥ the patch count find no block
   * rows (PARAMS_GLSL) and are never read.
   */
  private rankSearch(search: RankSearch, result: RenderTarget, blockRows: number): void {
    const gl = this.gl;
    for (let level = 0; level < SEARCH_LEVELS; level++) {
      if (level > 0) gl.bindTexture(gl.TEXTURE_2D, this.search[(level - 1) % 2]!.textures[0]!);
      this.draw(level === 0 ? search.countFirst : search.count, this.blockC!, BLOCKS_PER_ROW, blockRows);
      this.draw(
        level === 0 ? search.selectFirst : search.select,
        this.search[level % 2]!,
        BLOCKS_PER_ROW,
        blockRows,
      );
    }
    // Still bound to the search unit after this: the last level's interval, which no later pass
    // renders into (the next search's first level writes the other texture, then binds afresh).
    gl.bindTexture(gl.TEXTURE_2D, this.search[(SEARCH_LEVELS - 1) % 2]!.textures[0]!);
    this.draw(search.value, this.blockValue!, BLOCKS_PER_ROW, blockRows);
    this.draw(search.result, result, BLOCKS_PER_ROW, blockRows);
  }

  /**
   * Binds state and textures and uploads the parameters, so that the tracker's passes (which read
   * both) can run before `runFrame`.
   */
  beginFrame(input: FramePassInput): void {
    // Unknown: another renderer or the tracker may have set it.
    this.viewportWidth = this.viewportHeight = -1;
    // The last frame's tiles become the previous ones; this frame's go to the other target
    // (bound here with the rest: the tiles pass renders into a target the pack pass reads).
    const previous = this.frameTiles!;
    this.frameTiles = this.previousFrameTiles!;
    this.previousFrameTiles = previous;
    this.bindState(input.frameTexture, input.trackState);
    this.uploadParams(input.paramTexels);
  }

  /** The passes, the results into row `packRow` of the pack target. `beginFrame` first. */
  runFrame(input: FramePassInput, packRow: number): void {
    const gl = this.gl;
    const { patchCount, atlasRowsUsed } = input;
    this.viewportWidth = this.viewportHeight = -1;
    if (input.trackState !== null) {
      // The tracker's passes ran between beginFrame and now; its newest state goes to the unit.
      gl.activeTexture(gl.TEXTURE0 + UNIT.trackState);
      gl.bindTexture(gl.TEXTURE_2D, input.trackState);
    }
    if (patchCount > 0 && atlasRowsUsed > 0) {
      const blockRows = atlasRowsUsed / BLOCK_HEIGHT;
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.atlas!.framebuffer);
      this.setViewport(ATLAS_WIDTH, this.atlasRows);
      gl.useProgram(this.gather.program);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, patchCount);
      // From here to the robust sums every pass draws with the block viewport (rankSearch says why).
      this.draw(this.blockSum, this.blockA!, BLOCKS_PER_ROW, blockRows);
      this.draw(this.moments, this.momentsA, BLOCKS_PER_ROW, blockRows);
      gl.activeTexture(gl.TEXTURE0 + UNIT.search);
      this.rankSearch(this.medianSearch, this.center, blockRows);
      this.rankSearch(this.madSearch, this.scale, blockRows);
      this.draw(this.robustBlockSum, this.blockB!, BLOCKS_PER_ROW, blockRows);
    }
    this.draw(
      this.frameTilesProgram,
      this.frameTiles!,
      Math.ceil(input.frameWidth / FRAME_TILE),
      Math.ceil(input.frameHeight / FRAME_TILE),
    );
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.packTarget.framebuffer);
    gl.viewport(0, packRow, 1 + PACK_TEXELS_PER_PATCH * patchCount, 1);
    gl.useProgram(this.pack.program);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  /** Reads `rows` rows of results from `firstRow` into read-back slot `slot` (returns at once). */
  issueReadback(slot: number, patchCount: number, firstRow: number, rows: number): void {
    this.readback.issue(
      slot,
      this.packTarget.framebuffer,
      1 + PACK_TEXELS_PER_PATCH * patchCount,
      firstRow,
      rows,
    );
  }

  /** Frees every GL object this owns. */
  dispose(): void {
    const gl = this.gl;
    for (const program of this.programs) program.dispose();
    this.programs.length = 0;
    gl.deleteTexture(this.params);
    gl.deleteTexture(this.lut);
    gl.deleteVertexArray(this.vao);
    for (const target of [
      this.atlas,
      this.blockA,
      this.blockB,
      this.blockC,
      this.blockValue,
      this.frameTiles,
      this.previousFrameTiles,
      this.momentsA,
      ...this.search,
      this.center,
      this.scale,
      this.packTarget,
    ]) {
      disposeRenderTarget(gl, target);
    }
    this.atlas =
      this.blockA =
      this.blockB =
      this.blockC =
      this.blockValue =
      this.frameTiles =
      this.previousFrameTiles =
        null;
    this.readback.dispose();
  }
}
