/**
 * The sky's N shadow maps in one depth texture (an atlas of N square tiles), sampled in a loop:
 * two texture units for any N, where stock three.js spends one unit and one varying per shadowed
 * light and stops linking at 28 lights in headless Chromium (16 units on many phones; docs/design.md).
 *
 * The sky lights are fixed in the world, so a tile stays valid until a caster moves: the atlas
 * is baked once and re-baked progressively, a few tiles per frame, when something changes. Each
 * tile keeps the frame it was rendered with (light direction l, caster sphere c and R) in a small
 * float texture, so a half re-baked atlas is still consistent tile by tile.
 *
 * Frames texture, RGBA32F, N × 2 texels: row 0 = (l.xyz, R), row 1 = (c.xyz, w), world frame;
 * R = 0 marks a tile with no casters (fully lit); w is light i's weight, its share of the sky's
 * radiance (1 for the uniform sky of Eq. 14; the rig's `skyModel` sets others).
 *
 * Tiles are drawn in batches (shaders/skyAtlasBatchShader.ts): one instanced draw clears the
 * stale tiles and one per caster fills them all, instead of a render pass per tile. Casters
 * that are themselves InstancedMesh fall back to a pass per tile.
 */
import {
  AlwaysDepth,
  BackSide,
  DataTexture,
  DoubleSide,
  FrontSide,
  InstancedMesh,
  PlaneGeometry,
  Scene,
  ShaderMaterial,
  Vector2,
  Vector4,
  type IUniform,
  type Side,
  DepthTexture,
  FloatType,
  NearestFilter,
  OrthographicCamera,
  RGBAFormat,
  Vector3,
  WebGLRenderTarget,
  type WebGLRenderer,
} from 'three';
import { bindWholeTarget, createDepthTarget } from './depthTarget.js';
import { aimShadowCamera } from './shadowFrame.js';
import { MAX_BATCH_TILES, type ShadowCasterSet } from './shadowCasterSet.js';
import { SKY_ATLAS_BATCH_SHADER, SKY_ATLAS_CLEAR_SHADER } from './shaders/skyAtlasBatchShader.js';

const l = new Vector3();
const right = new Vector3();
const up = new Vector3();

export class SkyShadowAtlas {
  readonly count: number;
  readonly tileSizePx: number;
  /** Tiles per row and number of rows. */
  readonly columns: number;
  readonly rows: number;
  readonly target: WebGLRenderTarget;
  /** The atlas, as a shadow sampler (hardware depth comparison, 2×2 bilinear PCF). */
  readonly depthTexture: DepthTexture;
  /** Per-tile frames, see the module comment. */
  readonly frames: DataTexture;
  private readonly frameData: Float32Array;
  private readonly weights: Float32Array;
  private readonly camera = new OrthographicCamera();
  private pending = 0;
  private cursor = 0;
  private cleared = false;
  /** The lights' directions as a texture for the batch shader (fixed for the atlas's N). */
  private readonly directions: DataTexture;
  private readonly batchUniforms: Record<string, IUniform>;
  private readonly batchMaterials: Record<Side, ShaderMaterial>;
  private readonly clearMaterial: ShaderMaterial;
  private readonly clearQuads: InstancedMesh;
  private readonly clearScene = new Scene();

  /** `directionsWorld`: the N lights (x y z each, unit, world), fixed for this atlas. */
  constructor(count: number, tileSizePx: number, directionsWorld: Float32Array) {
    this.count = count;
    this.tileSizePx = tileSizePx;
    this.columns = Math.ceil(Math.sqrt(count));
    this.rows = Math.ceil(count / this.columns);
    ({ target: this.target, depthTexture: this.depthTexture } = createDepthTarget(
      this.columns * tileSizePx,
      this.rows * tileSizePx,
      'compare',
      'lumbra.skyShadowAtlas',
    ));
    this.frameData = new Float32Array(count * 2 * 4);
    this.weights = new Float32Array(count).fill(1);
    this.frames = new DataTexture(this.frameData, count, 2, RGBAFormat, FloatType);
    this.frames.minFilter = NearestFilter;
    this.frames.magFilter = NearestFilter;
    this.frames.generateMipmaps = false;
    this.frames.name = 'lumbra.skyShadowFrames';
    this.frames.needsUpdate = true;

    const directionData = new Float32Array(count * 4);
    for (let i = 0; i < count; i++) directionData.set(directionsWorld.subarray(3 * i, 3 * i + 3), 4 * i);
    this.directions = new DataTexture(directionData, count, 1, RGBAFormat, FloatType);
    this.directions.minFilter = NearestFilter;
    this.directions.magFilter = NearestFilter;
    this.directions.generateMipmaps = false;
    this.directions.name = 'lumbra.skyLightDirections';
    this.directions.needsUpdate = true;
    this.batchUniforms = {
      lumbraSkyDirections: { value: this.directions },
      lumbraBatchSphere: { value: new Vector4() },
      lumbraBatchFirstTile: { value: 0 },
      lumbraBatchTileCount: { value: count },
      lumbraBatchAtlasGrid: { value: new Vector2(this.columns, this.rows) },
    };
    const batchMaterial = (side: Side): ShaderMaterial =>
      new ShaderMaterial({
        name: SKY_ATLAS_BATCH_SHADER.name,
        uniforms: this.batchUniforms,
        vertexShader: SKY_ATLAS_BATCH_SHADER.vertexShader,
        fragmentShader: SKY_ATLAS_BATCH_SHADER.fragmentShader,
        side,
        colorWrite: false,
      });
    this.batchMaterials = {
      [FrontSide]: batchMaterial(FrontSide),
      [BackSide]: batchMaterial(BackSide),
      [DoubleSide]: batchMaterial(DoubleSide),
    } as Record<Side, ShaderMaterial>;
    this.clearMaterial = new ShaderMaterial({
      name: SKY_ATLAS_CLEAR_SHADER.name,
      uniforms: this.batchUniforms,
      vertexShader: SKY_ATLAS_CLEAR_SHADER.vertexShader,
      fragmentShader: SKY_ATLAS_CLEAR_SHADER.fragmentShader,
      depthFunc: AlwaysDepth,
      colorWrite: false,
    });
    this.clearQuads = new InstancedMesh(new PlaneGeometry(2, 2), this.clearMaterial, MAX_BATCH_TILES);
    this.clearQuads.frustumCulled = false;
    this.clearQuads.renderOrder = -1; // before the casters
    this.clearScene.add(this.clearQuads);
    this.clearScene.matrixWorldAutoUpdate = false;
  }

  /**
   * Allocates the atlas on the GPU and clears it to "lit", once; before that its sampler has no
   * texture behind it. Call between offscreen-pass brackets.
   */
  prepare(renderer: WebGLRenderer): void {
    if (this.cleared) return;
    bindWholeTarget(renderer, this.target, true);
    this.cleared = true;
  }

  get isPrepared(): boolean {
    return this.cleared;
  }

  /** Tiles still to render before the atlas matches the casters. */
  get pendingTiles(): number {
    return this.pending;
  }

  /** Every tile must be re-rendered (casters moved, or the light directions changed). */
  invalidate(): void {
    this.pending = this.count;
  }

  /** Light i's weight w_i (x per light, ≥ 0; the uniform sky: all 1). Takes effect at once. */
  setWeights(weights: Float32Array): void {
    for (let i = 0; i < this.count; i++) {
      this.weights[i] = weights[i]!;
      this.frameData[4 * (this.count + i) + 3] = weights[i]!;
    }
    this.frames.needsUpdate = true;
  }

  /** No casters: every tile is lit. Stores the directions (world, x y z per light) with R = 0. */
  setUnshadowed(directionsWorld: Float32Array): void {
    for (let i = 0; i < this.count; i++) this.writeFrame(i, directionsWorld, 0, 0, 0, 0);
    this.pending = 0;
    this.frames.needsUpdate = true;
  }

  /**
   * Renders up to `maxTiles` stale tiles, round robin, for the lights `directionsWorld` (x y z
   * per light, unit, world) and the casters' stand-ins. Call between offscreen-pass brackets.
   * Returns the number of tiles rendered.
   */
  renderTiles(
    renderer: WebGLRenderer,
    casters: ShadowCasterSet,
    directionsWorld: Float32Array,
    maxTiles: number,
  ): number {
    this.prepare(renderer);
    const tiles = Math.min(this.pending, Math.max(0, Math.floor(maxTiles)));
    if (tiles === 0) return 0;
    const sphere = casters.boundsWorld;
    if (casters.batchable) this.renderBatch(renderer, casters, tiles);
    else
      for (let k = 0; k < tiles; k++)
        this.renderTile(renderer, casters, directionsWorld, (this.cursor + k) % this.count);
    for (let k = 0; k < tiles; k++) {
      this.writeFrame(
        (this.cursor + k) % this.count,
        directionsWorld,
        sphere.radius,
        sphere.center.x,
        sphere.center.y,
        sphere.center.z,
      );
    }
    this.cursor = (this.cursor + tiles) % this.count;
    this.pending -= tiles;
    this.frames.needsUpdate = true;
    return tiles;
  }

  dispose(): void {
    this.target.dispose(); // also frees the depth texture it owns
    this.depthTexture.dispose();
    this.frames.dispose();
    this.directions.dispose();
    for (const material of Object.values(this.batchMaterials)) material.dispose();
    this.clearMaterial.dispose();
    this.clearQuads.geometry.dispose();
    this.clearQuads.dispose();
  }

  /** Tiles cursor … cursor + tiles − 1 (mod N): one draw clears them, one per caster fills them. */
  private renderBatch(renderer: WebGLRenderer, casters: ShadowCasterSet, tiles: number): void {
    const target = this.target;
    const sphere = casters.boundsWorld;
    this.batchUniforms.lumbraBatchFirstTile!.value = this.cursor;
    (this.batchUniforms.lumbraBatchSphere!.value as Vector4).set(
      sphere.center.x,
      sphere.center.y,
      sphere.center.z,
      sphere.radius,
    );
    bindWholeTarget(renderer, target, false);
    this.clearQuads.count = tiles;
    renderer.render(this.clearScene, this.camera);
    casters.prepareBatch(tiles, this.batchMaterials);
    renderer.render(casters.batchScene, this.camera);
  }

  private renderTile(
    renderer: WebGLRenderer,
    casters: ShadowCasterSet,
    directionsWorld: Float32Array,
    i: number,
  ): void {
    const target = this.target;
    const sphere = casters.boundsWorld;
    const t = this.tileSizePx;
    const x = (i % this.columns) * t;
    const y = Math.floor(i / this.columns) * t;
    target.viewport.set(x, y, t, t);
    target.scissor.set(x, y, t, t);
    target.scissorTest = true;
    renderer.setRenderTarget(target);
    renderer.clear(false, true, false);
    l.set(directionsWorld[3 * i]!, directionsWorld[3 * i + 1]!, directionsWorld[3 * i + 2]!);
    aimShadowCamera(this.camera, l, sphere.center, sphere.radius, right, up);
    renderer.render(casters.scene, this.camera);
    target.scissorTest = false;
  }

  private writeFrame(
    i: number,
    directionsWorld: Float32Array,
    radius: number,
    cx: number,
    cy: number,
    cz: number,
  ): void {
    const d = this.frameData;
    d[4 * i] = directionsWorld[3 * i]!;
    d[4 * i + 1] = directionsWorld[3 * i + 1]!;
    d[4 * i + 2] = directionsWorld[3 * i + 2]!;
    d[4 * i + 3] = radius;
    const j = 4 * (this.count + i);
    d[j] = cx;
    d[j + 1] = cy;
    d[j + 2] = cz;
    d[j + 3] = this.weights[i]!;
  }
}
