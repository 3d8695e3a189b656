/**
 * DaylightRig: the sun and N sky lights of Bertolini & Madsen 2020 (Sec. 3.3), driven by the
 * estimator's output, with the shadows of both: the sun's soft map and the sky's atlas.
 *
 * Intensities (Eq. 14): the sun carries E⊥sun along ŝ; each sky light carries E⊥sky / W with
 * W = Σ n_up·l_i, so that an unoccluded horizontal white Lambertian surface receives exactly
 * (n·ŝ)·E⊥sun + E⊥sky per channel, in the camera's linear units: the augmentation's pixels are
 * in the units of the decoded video by construction. Specular comes from the sun only.
 *
 * The rig does not use three.js's light objects: materials extended by `augmentMaterial` and the
 * `ShadowCatcher` read its uniforms (a record shared by reference), so N is not limited by
 * texture units or varyings and changes at run time without a recompile. Its own position and
 * rotation do not matter: every direction is in the world frame (y up, x east, −z north).
 *
 * Per frame: `rig.setDaylight(estimate)` (any time), then `rig.update(renderer)` before
 * `renderer.render(scene, camera)`. Nothing is allocated in either once the casters are known.
 *
 * References
 * - Bertolini & Madsen 2020, Sec. 3.3, Eq. 14 and 15.
 */
import { Object3D, Vector3, type Box3, type Mesh, type WebGLRenderer } from 'three';
import type { DaylightInput } from './daylightInput.js';
import { createDaylightUniforms, type DaylightUniforms } from './daylightUniforms.js';
import {
  assertStandardDepth,
  beginOffscreenPasses,
  endOffscreenPasses,
  newSavedRendererState,
} from './offscreenPass.js';
import { assertWebGLRenderer, checkRendererOutput, shouldWarn, warnMisuse } from './misuseWarnings.js';
import { ShadowCasterSet } from './shadowCasterSet.js';
import { SkyShadowAtlas } from './skyShadowAtlas.js';
import { MAX_SKY_LIGHTS, skyCosineWeight, skyLightDirections } from './skyLightDirections.js';
import { SunShadowMap } from './sunShadowMap.js';
import { RAD_PER_DEG } from '../math/angles.js';
import { cieSkyLightWeights, type CieClearSkyType } from '../solar/cieStandardSky.js';

export interface DaylightRigOptions {
  /** N, the number of sky lights, 1–256. */
  skyLightCount: number;
  /** Side of one sky shadow tile, px. The atlas is ⌈√N⌉ tiles wide. */
  skyShadowTileSizePx: number;
  /** Side of the sun's shadow map, px. */
  sunShadowMapSizePx: number;
  /** Sky tiles re-rendered per `update()` while the atlas is stale (progressive re-bake). */
  skyTilesPerUpdate: number;
  /** The sun's angular diameter, degrees; sets the penumbra. 0.53° (mean; 0.524–0.542° over a year). */
  sunAngularDiameterDeg: number;
  /** The sun map is re-rendered once the sun has turned by more than this, degrees. */
  sunRedrawAngleDeg: number;
  /**
   * Bounce light: augmented objects are lit from below by the ground, at the radiance of the
   * lit and shadow patches (`setGroundRadiance`, or `groundRadianceLit`/`…Shadow` in
   * `setDaylight`), the object's own sun shadow darkening part of it. Off by default.
   */
  groundBounce: boolean;
  /**
   * The sky's radiance over its lights: 'uniform' (Eq. 14, the paper's) or a CIE standard clear
   * sky (CIE S 011/E:2003 type 12, 'cie-clear', or type 13, 'cie-clear-polluted'), each light
   * weighted by the CIE relative luminance for the current sun and normalised so that level open
   * ground still receives E⊥sky (src/solar/cieStandardSky.ts). Default 'uniform'.
   */
  skyModel: SkyModel;
}

export type SkyModel = 'uniform' | 'cie-clear' | 'cie-clear-polluted';
const CIE_TYPE: Readonly<Record<Exclude<SkyModel, 'uniform'>, CieClearSkyType>> = {
  'cie-clear': 12,
  'cie-clear-polluted': 13,
};

/**
 * Something whose GPU state derives from the rig's sky shadows (a catcher's baked sky
 * visibility); the rig's `update()` refreshes it.
 */
export interface SkyShadowDependent {
  isSkyShadowStale(skyShadowVersion: number): boolean;
  updateSkyShadow(renderer: WebGLRenderer, rig: DaylightRig, skyShadowVersion: number): void;
}

export const DEFAULT_DAYLIGHT_RIG_OPTIONS: Readonly<DaylightRigOptions> = Object.freeze({
  skyLightCount: 64,
  skyShadowTileSizePx: 128,
  sunShadowMapSizePx: 1024,
  skyTilesPerUpdate: 16,
  sunAngularDiameterDeg: 0.53,
  sunRedrawAngleDeg: 0.05,
  groundBounce: false,
  skyModel: 'uniform',
});

export class DaylightRig extends Object3D {
  readonly isDaylightRig = true;
  override readonly type: string = 'DaylightRig';
  readonly options: Readonly<DaylightRigOptions>;
  /** Shared by reference with every lit material; read-only for users. */
  readonly uniforms: DaylightUniforms = createDaylightUniforms();
  /**
   * Root of the objects that cast shadows (every visible Mesh with `castShadow` under it), usually
   * the augmentation. Null: no shadows.
   */
  shadowCasters: Object3D | null = null;

  /** E⊥sun and E⊥sky as last set (camera-linear, per channel), and ŝ (unit, world). */
  readonly sunIrradiance = new Vector3();
  readonly skyIrradiance = new Vector3();
  readonly sunDirectionWorld = new Vector3(0, 1, 0);
  /**
   * The ground's radiance in the sun and in shadow (camera-linear, per channel) as last set; what
   * the bounce light uses when `options.groundBounce` is on (zeros: none yet).
   */
  readonly groundRadianceLit = new Vector3();
  readonly groundRadianceShadow = new Vector3();

  private skyCount = 0;
  private skyDirectionsWorld: Float32Array = new Float32Array(0);
  private skyWeight = 1;
  /** Per-light CIE weights (skyModel ≠ 'uniform') and the sun they were computed for. */
  private lightWeights: Float32Array = new Float32Array(0);
  private readonly weightsSunWorld = new Vector3(0, 0, 0);
  private atlas: SkyShadowAtlas | null = null;
  private readonly sunMap: SunShadowMap;
  private readonly casters = new ShadowCasterSet();
  private readonly saved = newSavedRendererState();
  private readonly scratch = new Vector3();
  private readonly sunArray = new Float32Array(3);
  private disposed = false;
  private skyShadowVersionCounter = 0;
  private tilesSinceVersion = 0;
  private readonly dependents: SkyShadowDependent[] = [];
  /** The `shadowCasters` root last checked for casters (undefined: never checked). */
  private checkedCasterRoot: Object3D | null | undefined = undefined;
  /** A root without casters is re-checked each update until it has some, or was warned about. */
  private castersUnchecked = false;
  private visibleMeshes = 0;
  private readonly countMesh = (object: Object3D): void => {
    if ((object as Mesh).isMesh === true) this.visibleMeshes++;
  };

  constructor(options: Partial<DaylightRigOptions> = {}) {
    super();
    this.name = 'DaylightRig';
    const merged: DaylightRigOptions = { ...DEFAULT_DAYLIGHT_RIG_OPTIONS, ...options };
    for (const key of ['skyShadowTileSizePx', 'sunShadowMapSizePx'] as const) {
      if (!Number.isInteger(merged[key]) || merged[key] < 8 || merged[key] > 8192)
        throw new RangeError(`${key} ${merged[key]} is not an integer in [8, 8192]`);
    }
    if (!(merged.skyTilesPerUpdate >= 1))
      throw new RangeError(`skyTilesPerUpdate ${merged.skyTilesPerUpdate} is not ≥ 1`);
    if (!['uniform', 'cie-clear', 'cie-clear-polluted'].includes(merged.skyModel))
      throw new RangeError(
        `skyModel ${JSON.stringify(merged.skyModel)} is not 'uniform', 'cie-clear' or 'cie-clear-polluted'`,
      );
    if (!(merged.sunAngularDiameterDeg >= 0 && merged.sunAngularDiameterDeg < 10))
      throw new RangeError(`sunAngularDiameterDeg ${merged.sunAngularDiameterDeg} is not in [0, 10)`);
    this.options = Object.freeze(merged);
    this.sunMap = new SunShadowMap(merged.sunShadowMapSizePx);
    const u = this.uniforms;
    // The shadow maps' samplers stay on three.js's empty textures until update() allocates the
    // maps: a sampler on a never-drawn depth texture is a GL error (INVALID_OPERATION in ANGLE).
    u.lumbraSunShadowDepth.value = null;
    u.lumbraSunShadowDirectionWorld.value = this.sunMap.directionWorld;
    u.lumbraSunShadowSphere.value = this.sunMap.sphereWorld;
    u.lumbraSunAngularRadiusTan.value = Math.tan(0.5 * merged.sunAngularDiameterDeg * RAD_PER_DEG);
    u.lumbraSkyTileSizePx.value = merged.skyShadowTileSizePx;
    this.skyLightCount = merged.skyLightCount;
  }

  /** N. Setting it re-spreads the lights, keeps E⊥sky, and re-bakes the sky shadows progressively. */
  get skyLightCount(): number {
    return this.skyCount;
  }

  set skyLightCount(count: number) {
    if (!Number.isInteger(count) || count < 1 || count > MAX_SKY_LIGHTS) {
      throw new RangeError(`sky light count ${count} is not an integer in [1, ${MAX_SKY_LIGHTS}]`);
    }
    if (count === this.skyCount) return;
    this.skyCount = count;
    this.skyDirectionsWorld = skyLightDirections(count);
    this.skyWeight = skyCosineWeight(this.skyDirectionsWorld, count); // Eq. 14: W = Σ n_up·l_i
    this.atlas?.dispose();
    this.atlas = new SkyShadowAtlas(count, this.options.skyShadowTileSizePx, this.skyDirectionsWorld);
    this.atlas.setUnshadowed(this.skyDirectionsWorld);
    this.lightWeights = new Float32Array(count);
    this.weightsSunWorld.set(0, 0, 0);
    this.refreshSkyWeights();
    if (this.casters.count > 0) this.atlas.invalidate();
    this.skyShadowVersionCounter++;
    const u = this.uniforms;
    u.lumbraSkyLightCount.value = count;
    u.lumbraSkyFrames.value = this.atlas.frames;
    u.lumbraSkyAtlas.value = null; // until update() allocates it (see the constructor)
    u.lumbraSkyAtlasGrid.value.set(this.atlas.columns, this.atlas.rows);
    this.refreshIrradianceUniforms();
  }

  /** The sky lights' directions (x y z per light, unit, world, toward the light). A copy. */
  getSkyLightDirectionsWorld(): Float32Array {
    return this.skyDirectionsWorld.slice(0, 3 * this.skyCount);
  }

  /** W = Σ n_up·l_i of Eq. 14. */
  get skyCosineWeight(): number {
    return this.skyWeight;
  }

  /**
   * Changes whenever the sky shadows do: N changed, casters gone, or the atlas re-baked (complete,
   * or N tiles redrawn since the last change while a caster keeps moving).
   */
  get skyShadowVersion(): number {
    return this.skyShadowVersionCounter;
  }

  /** The casters' bounding sphere the shadows are fitted to (world; radius 0: no casters). */
  get shadowCasterBoundsWorld(): { readonly center: Vector3; readonly radius: number } {
    return this.casters.boundsWorld;
  }

  /** The casters' axis-aligned bounding box (world; empty: no casters). The rig's own: do not modify. */
  get shadowCasterBoxWorld(): Readonly<Box3> {
    return this.casters.boxWorld;
  }

  /** The sky lights' directions, x y z per light, world (the rig's own array: do not modify). */
  get skyLightDirectionsWorldView(): Float32Array {
    return this.skyDirectionsWorld;
  }

  /** Registers something the rig's `update()` must refresh after the sky shadows change. */
  addSkyShadowDependent(dependent: SkyShadowDependent): void {
    if (!this.dependents.includes(dependent)) this.dependents.push(dependent);
  }

  removeSkyShadowDependent(dependent: SkyShadowDependent): void {
    const i = this.dependents.indexOf(dependent);
    if (i >= 0) this.dependents.splice(i, 1);
  }

  /** Sky shadow tiles still to render (0: the atlas matches the casters). */
  get pendingSkyShadowTiles(): number {
    return this.atlas?.pendingTiles ?? 0;
  }

  /**
   * Takes the estimator's output (a `DaylightEstimate`, a `FilteredDaylight` or any object of
   * that shape). With `hasEstimate === false`, or a non-finite or negative irradiance, the
   * irradiances are kept as they were; a sun direction, when given and non-zero, is always taken.
   */
  setDaylight(daylight: DaylightInput): this {
    const direction = daylight.sunDirectionWorld;
    if (direction) this.setSunDirectionWorld(direction[0] ?? NaN, direction[1] ?? NaN, direction[2] ?? NaN);
    if (daylight.hasEstimate === false) return this;
    const sun = daylight.sunIrradiance;
    const sky = daylight.skyIrradiance;
    if (!isIrradiance(sun) || !isIrradiance(sky)) {
      if (shouldWarn(this, 'invalid-irradiance'))
        warnMisuse(
          `DaylightRig.setDaylight() got sunIrradiance [${Array.from(sun ?? [])}] and skyIrradiance ` +
            `[${Array.from(sky ?? [])}], not three finite numbers ≥ 0 each, and keeps the last irradiances ` +
            `(black before the first valid estimate); pass an estimate whose hasEstimate is true, or ` +
            `hasEstimate: false to hold the light on purpose.`,
        );
      return this;
    }
    this.sunIrradiance.set(sun[0]!, sun[1]!, sun[2]!);
    this.skyIrradiance.set(sky[0]!, sky[1]!, sky[2]!);
    const groundLit = daylight.groundRadianceLit;
    const groundShadow = daylight.groundRadianceShadow;
    if (groundLit && groundShadow) this.setGroundRadiance(groundLit, groundShadow);
    this.refreshIrradianceUniforms();
    return this;
  }

  /**
   * The ground's radiance, per channel, camera-linear units: `lit` of the sunlit ground (the lit
   * patch's mean), `shadow` of the ground in shadow (the shadow patch's). The bounce light uses
   * them when `options.groundBounce` is on. Values that are not three finite numbers ≥ 0 each
   * are ignored (the last ones stay).
   */
  setGroundRadiance(lit: ArrayLike<number>, shadow: ArrayLike<number>): this {
    if (!isIrradiance(lit) || !isIrradiance(shadow)) return this;
    this.groundRadianceLit.set(lit[0]!, lit[1]!, lit[2]!);
    this.groundRadianceShadow.set(shadow[0]!, shadow[1]!, shadow[2]!);
    this.refreshIrradianceUniforms();
    return this;
  }

  /** The ground plane's height, world y (m): where the bounce light comes from. Default 0. */
  get groundHeightWorld(): number {
    return this.uniforms.lumbraGroundHeightWorld.value;
  }

  set groundHeightWorld(y: number) {
    if (!Number.isFinite(y)) throw new RangeError(`groundHeightWorld ${y} is not a finite number`);
    this.uniforms.lumbraGroundHeightWorld.value = y;
  }

  /**
   * ŝ, world frame (need not be unit length). A zero or non-finite vector is ignored (with a
   * warning, once).
   */
  setSunDirectionWorld(x: number, y: number, z: number): this {
    const length = Math.hypot(x, y, z);
    if (!(length > 0) || !Number.isFinite(length)) {
      if (shouldWarn(this, 'invalid-sun-direction'))
        warnMisuse(
          `DaylightRig.setSunDirectionWorld(${x}, ${y}, ${z}) has no direction (zero or not finite) and is ` +
            `ignored: the sun stays at [${this.sunDirectionWorld.toArray()}]; pass the estimate's ` +
            `sunDirectionWorld, or sunDirectionWorld(zenith, azimuth) of lumbra's solarPosition.`,
        );
      return this;
    }
    this.sunDirectionWorld.set(x / length, y / length, z / length);
    this.uniforms.lumbraSunDirectionWorld.value.copy(this.sunDirectionWorld);
    this.refreshSkyWeights();
    this.refreshIrradianceUniforms();
    return this;
  }

  /**
   * Brings the shadows up to date: finds moved casters, re-renders the sun map when stale, and
   * up to `maxSkyTiles` stale sky tiles. Call before each `renderer.render`. Restores the
   * renderer's render target, auto-clear and WebXR flags.
   */
  update(renderer: WebGLRenderer, maxSkyTiles: number = this.options.skyTilesPerUpdate): void {
    if (this.disposed) throw new Error('lumbra/three: DaylightRig.update() after dispose()');
    assertWebGLRenderer(renderer, 'DaylightRig.update()');
    checkRendererOutput(renderer);
    const atlas = this.atlas!;
    const changed = this.casters.sync(this.shadowCasters);
    const hasCasters = this.casters.count > 0 && this.casters.boundsWorld.radius > 0;
    if (changed || this.checkedCasterRoot !== this.shadowCasters || this.castersUnchecked)
      this.checkCasters();
    if (changed) {
      if (hasCasters) {
        atlas.invalidate();
        this.sunMap.invalidate();
      } else {
        atlas.setUnshadowed(this.skyDirectionsWorld);
        this.sunMap.setUnshadowed();
        this.skyShadowVersionCounter++;
      }
    }
    const prepare = !this.sunMap.isPrepared || !atlas.isPrepared;
    const sunStale =
      hasCasters &&
      this.sunDirectionWorld.y > 0 &&
      this.sunMap.isStale(this.sunDirectionWorld, Math.cos(this.options.sunRedrawAngleDeg * RAD_PER_DEG));
    const tilesStale = hasCasters && atlas.pendingTiles > 0;
    if (!prepare && !sunStale && !tilesStale && !this.dependentsStale()) return;
    assertStandardDepth(renderer);
    beginOffscreenPasses(renderer, this.saved);
    try {
      if (prepare) {
        this.sunMap.prepare(renderer);
        atlas.prepare(renderer);
        this.uniforms.lumbraSunShadowDepth.value = this.sunMap.depthTexture;
        this.uniforms.lumbraSkyAtlas.value = atlas.depthTexture;
      }
      if (sunStale) this.sunMap.render(renderer, this.casters, this.scratch.copy(this.sunDirectionWorld));
      if (tilesStale) {
        // Dependents (a catcher's baked sky map: N look-ups per texel) follow whole sweeps of the
        // atlas, not every tile: once it is complete, or once N tiles have been redrawn while a
        // caster keeps moving.
        this.tilesSinceVersion += atlas.renderTiles(
          renderer,
          this.casters,
          this.skyDirectionsWorld,
          maxSkyTiles,
        );
        if (atlas.pendingTiles === 0 || this.tilesSinceVersion >= this.skyCount) {
          this.skyShadowVersionCounter++;
          this.tilesSinceVersion = 0;
        }
      }
      for (let i = 0; i < this.dependents.length; i++)
        this.dependents[i]!.updateSkyShadow(renderer, this, this.skyShadowVersionCounter);
    } finally {
      endOffscreenPasses(renderer, this.saved);
    }
  }

  /** Marks every shadow stale (e.g. after changing a caster's geometry in place). */
  invalidateShadows(): void {
    this.atlas?.invalidate();
    this.sunMap.invalidate();
  }

  /** Frees the shadow maps, the frames texture and the depth materials. */
  override dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    super.dispose();
    this.atlas?.dispose();
    this.sunMap.dispose();
    this.casters.dispose();
    this.dependents.length = 0;
    this.removeFromParent();
  }

  /** Says once when nothing will cast a shadow although a shadow is plainly wanted. */
  private checkCasters(): void {
    const root = this.shadowCasters;
    this.checkedCasterRoot = root;
    this.castersUnchecked = false;
    if (this.casters.count > 0) return;
    if (root === null) {
      if (this.dependents.length > 0 && shouldWarn(this, 'no-shadow-casters'))
        warnMisuse(
          `rig.shadowCasters is null, so nothing shadows the ShadowCatcher; set rig.shadowCasters = ` +
            `model (the augmentation, its meshes with castShadow = true).`,
        );
      return;
    }
    // Meshes may still be on their way (a loading glTF): look again next update until they come.
    this.visibleMeshes = 0;
    root.traverseVisible(this.countMesh);
    if (this.visibleMeshes === 0) {
      this.castersUnchecked = true;
      return;
    }
    if (shouldWarn(this, 'casters-without-cast-shadow'))
      warnMisuse(
        `rig.shadowCasters (${root.name || root.type}) holds ${this.visibleMeshes} visible mesh(es) but none has ` +
          `castShadow = true, so the augmentation casts no shadow; set it on them, e.g. ` +
          `model.traverse((o) => { o.castShadow = true; }).`,
      );
  }

  private dependentsStale(): boolean {
    for (let i = 0; i < this.dependents.length; i++)
      if (this.dependents[i]!.isSkyShadowStale(this.skyShadowVersionCounter)) return true;
    return false;
  }

  /**
   * The CIE sky's per-light weights for the current sun, recomputed once the sun has turned by
   * more than sunRedrawAngleDeg (no allocation); dependents (a catcher's baked sky map) follow.
   */
  private refreshSkyWeights(): void {
    const model = this.options.skyModel;
    if (model === 'uniform' || !this.atlas) return;
    const s = this.sunDirectionWorld;
    if (this.weightsSunWorld.dot(s) > Math.cos(this.options.sunRedrawAngleDeg * RAD_PER_DEG)) return;
    this.weightsSunWorld.copy(s);
    const sun = this.sunArray;
    sun[0] = s.x;
    sun[1] = s.y;
    sun[2] = s.z;
    cieSkyLightWeights(CIE_TYPE[model], this.skyDirectionsWorld, this.skyCount, sun, this.lightWeights);
    this.atlas.setWeights(this.lightWeights);
    this.skyShadowVersionCounter++;
  }

  private refreshIrradianceUniforms(): void {
    const u = this.uniforms;
    // The earth shades the sun below the horizon: no sun term (docs/design.md).
    const sunUp = this.sunDirectionWorld.y > 0 ? 1 : 0;
    u.lumbraSunIrradiance.value.setRGB(
      sunUp * this.sunIrradiance.x,
      sunUp * this.sunIrradiance.y,
      sunUp * this.sunIrradiance.z,
    );
    const perLight = 1 / this.skyWeight; // Eq. 14: each sky light carries E⊥sky / W
    u.lumbraSkyIrradiancePerLight.value.setRGB(
      perLight * this.skyIrradiance.x,
      perLight * this.skyIrradiance.y,
      perLight * this.skyIrradiance.z,
    );
    u.lumbraSkyIrradiance.value.setRGB(this.skyIrradiance.x, this.skyIrradiance.y, this.skyIrradiance.z);
    // Off: zero radiance, which the shader skips (the option changes nothing then).
    const bounce = this.options.groundBounce ? 1 : 0;
    const lit = this.groundRadianceLit;
    const shadow = this.groundRadianceShadow;
    u.lumbraGroundRadianceLit.value.setRGB(bounce * lit.x, bounce * lit.y, bounce * lit.z);
    u.lumbraGroundRadianceShadow.value.setRGB(bounce * shadow.x, bounce * shadow.y, bounce * shadow.z);
  }
}

function isIrradiance(rgb: ArrayLike<number>): boolean {
  if (!rgb || rgb.length < 3) return false;
  for (let c = 0; c < 3; c++) {
    const v = rgb[c]!;
    if (!Number.isFinite(v) || v < 0) return false;
  }
  return true;
}
