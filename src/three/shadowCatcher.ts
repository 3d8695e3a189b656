/**
 * ShadowCatcher: a mesh on a real surface (by default a square on level ground) that darkens the
 * camera image where the augmentation shadows it, by Eq. 15, in linear light, with the shadow's
 * depth and colour from the estimate. Outside every virtual shadow it passes the camera image
 * through unchanged (the ratio is exactly 1).
 *
 * It reads the camera image from a `VideoBackground` (same texture, same uv mapping).
 */
import {
  Color,
  Mesh,
  PlaneGeometry,
  ShaderMaterial,
  UniformsUtils,
  Vector4,
  type BufferGeometry,
  type IUniform,
  type WebGLRenderer,
} from 'three';
import type { DaylightRig, SkyShadowDependent } from './daylightRig.js';
import { checkWebGLRenderer } from './misuseWarnings.js';
import { SkyVisibilityMap } from './skyVisibilityMap.js';
import { SHADOW_CATCHER_SHADER } from './shaders/shadowCatcherShader.js';
import { setVideoDecodeDefine, type VideoBackground } from './videoBackground.js';

export interface ShadowCatcherOptions {
  /** The surface's geometry, object frame; default a level square `size` wide (world units). */
  geometry?: BufferGeometry;
  /** Side of the default square, world units (metres in WebXR). Default 4. */
  size?: number;
  /** σ*_s: the real surface's sun visibility before the augmentation. Default 1. */
  sunVisibilityBefore?: number;
  /** V*_s: the real surface's sky visibility before the augmentation. Default 1. */
  skyVisibilityBefore?: number;
  /**
   * Side of the baked sky-visibility map, px; 0: loop over the N sky lights per pixel instead.
   * Default 128 for the default square, 0 for a `geometry` of your own (set it only if that
   * geometry is flat in its local xz-plane).
   */
  skyVisibilityMapSizePx?: number;
  /**
   * The augmentation's diffuse albedo (linear; one number or r, g, b in [0, 1]): the catcher then
   * adds the light the virtual objects reflect onto the surface where they hide its sky
   * (shaders/casterBounceGlsl.ts: a Lambertian sphere at the casters' bounding centre). Default:
   * none (the shader is then the plain Eq. 15 one). `catcher.casterAlbedo` changes it later.
   */
  casterAlbedo?: number | ArrayLike<number>;
  /**
   * E_occ: the irradiance known real surfaces (walls, canopies) reflect onto this surface where
   * the augmentation stands, per channel, linear, in the estimate's irradiance units (E⊥sun,
   * E⊥sky): π·Σ F_i·L_i, src/estimate/occluderBounce.ts. Added to the irradiance before and after
   * the augmentation alike, so that the virtual shadow keeps the wall's light the real ground
   * around it has. Default: none (the plain shader). `catcher.occluderIrradiance` changes it later.
   */
  occluderIrradiance?: ArrayLike<number>;
}

export const DEFAULT_SHADOW_CATCHER_SIZE = 4;
export const DEFAULT_SKY_VISIBILITY_MAP_SIZE_PX = 128;

export class ShadowCatcher extends Mesh<BufferGeometry, ShaderMaterial> implements SkyShadowDependent {
  readonly isShadowCatcher = true;
  /** The baked sky visibility, or null when the catcher loops over the sky lights per pixel. */
  readonly skyVisibilityMap: SkyVisibilityMap | null;
  private readonly rig: DaylightRig;
  private readonly background: VideoBackground;
  /** Whether the program has the bounce term (LUMBRA_CASTER_BOUNCE). */
  private casterBounce = false;
  /** Whether the program has the real surfaces' term (LUMBRA_OCCLUDER_BOUNCE). */
  private occluderBounce = false;

  constructor(rig: DaylightRig, background: VideoBackground, options: ShadowCatcherOptions = {}) {
    // Checked before anything is made, so that a bad option leaks nothing.
    const casterAlbedo = new Color(0, 0, 0);
    if (options.casterAlbedo !== undefined) setAlbedoRgb(casterAlbedo, options.casterAlbedo);
    const occluderIrradiance = new Color(0, 0, 0);
    if (options.occluderIrradiance !== undefined)
      setIrradianceRgb(occluderIrradiance, options.occluderIrradiance);
    let geometry = options.geometry;
    const mapSize = options.skyVisibilityMapSizePx ?? (geometry ? 0 : DEFAULT_SKY_VISIBILITY_MAP_SIZE_PX);
    if (!(Number.isInteger(mapSize) && mapSize >= 0 && mapSize <= 4096))
      throw new RangeError(`skyVisibilityMapSizePx ${mapSize} is not an integer in [0, 4096]`);
    const skyVisibilityMap = mapSize > 0 ? new SkyVisibilityMap(mapSize, rig.uniforms) : null;
    if (!geometry) {
      const size = options.size ?? DEFAULT_SHADOW_CATCHER_SIZE;
      geometry = new PlaneGeometry(size, size).rotateX(-Math.PI / 2); // level, facing +y
    }
    const own = UniformsUtils.clone(SHADOW_CATCHER_SHADER.uniforms) as Record<string, IUniform>;
    own.lumbraSunVisibilityBefore!.value = options.sunVisibilityBefore ?? 1;
    own.lumbraSkyVisibilityBefore!.value = options.skyVisibilityBefore ?? 1;
    // Always present (unused by a program without LUMBRA_CASTER_BOUNCE), so that the term can be
    // switched on after construction by a define alone.
    own.lumbraCasterAlbedo = { value: casterAlbedo };
    own.lumbraCasterSphere = { value: new Vector4(0, 0, 0, 0) };
    own.lumbraOccluderIrradiance = { value: occluderIrradiance };
    const material = new ShaderMaterial({
      name: SHADOW_CATCHER_SHADER.name,
      // Own uniforms cloned; the rig's and the video's shared by reference.
      uniforms: { ...own, ...rig.uniforms, ...background.videoUniforms, ...skyVisibilityMap?.uniforms },
      vertexShader: SHADOW_CATCHER_SHADER.vertexShader,
      fragmentShader: SHADOW_CATCHER_SHADER.fragmentShader,
      defines: {
        ...(background.decode === 'shader' ? { LUMBRA_VIDEO_DECODE_IN_SHADER: '' } : {}),
        ...(skyVisibilityMap ? { LUMBRA_SKY_VISIBILITY_MAP: '' } : {}),
      },
    });
    super(geometry, material);
    this.rig = rig;
    this.background = background;
    this.skyVisibilityMap = skyVisibilityMap;
    if (options.casterAlbedo !== undefined) this.casterAlbedo = options.casterAlbedo;
    if (options.occluderIrradiance !== undefined) this.occluderIrradiance = options.occluderIrradiance;
    if (skyVisibilityMap) rig.addSkyShadowDependent(this);
    this.name = 'ShadowCatcher';
    this.castShadow = false; // a real surface: it receives, never casts
    this.receiveShadow = true;
  }

  /** Follows the background's decode (it may switch, e.g. to a raw WebXR camera texture). */
  override onBeforeRender(renderer: WebGLRenderer): void {
    checkWebGLRenderer(renderer, this, 'the ShadowCatcher');
    setVideoDecodeDefine(this.material, this.background.decode);
    if (this.casterBounce) {
      const sphere = this.material.uniforms.lumbraCasterSphere as IUniform<Vector4>;
      // The reflecting sphere the bounce light assumes: the casters' box centre, its mean
      // half-extent as radius (a sphere's own radius for a sphere; the bounding sphere would be
      // √3 too wide).
      const box = this.rig.shadowCasterBoxWorld;
      if (box.isEmpty()) sphere.value.set(0, 0, 0, 0);
      else
        sphere.value.set(
          0.5 * (box.min.x + box.max.x),
          0.5 * (box.min.y + box.max.y),
          0.5 * (box.min.z + box.max.z),
          (box.max.x - box.min.x + box.max.y - box.min.y + box.max.z - box.min.z) / 6,
        );
    }
  }

  /** σ*_s, [0, 1]. */
  get sunVisibilityBefore(): number {
    return this.material.uniforms.lumbraSunVisibilityBefore!.value as number;
  }

  set sunVisibilityBefore(value: number) {
    this.material.uniforms.lumbraSunVisibilityBefore!.value = clamp01(value);
  }

  /** V*_s, [0, 1]. */
  get skyVisibilityBefore(): number {
    return this.material.uniforms.lumbraSkyVisibilityBefore!.value as number;
  }

  set skyVisibilityBefore(value: number) {
    this.material.uniforms.lumbraSkyVisibilityBefore!.value = clamp01(value);
  }

  /**
   * The augmentation's albedo for its bounce light (linear r, g, b; a copy), or null when the
   * term is off. Set one number or r, g, b in [0, 1] (validated like the option; the catcher's
   * state is unchanged when it throws) to follow the model, e.g. once its glTF has loaded, or
   * null to take the term out. Changing the albedo is one uniform (no allocation, no new
   * program); switching the term on or off changes the program (three.js compiles the other
   * variant once, when first drawn, unless it is still cached): make the catcher with the option
   * (0 if the model is not known yet) where it will be set later, so that the term is compiled
   * with the rest of the scene. Albedo 0 adds exactly nothing (the same floats as off).
   */
  get casterAlbedo(): [number, number, number] | null {
    if (!this.casterBounce) return null;
    const value = (this.material.uniforms.lumbraCasterAlbedo as IUniform<Color>).value;
    return [value.r, value.g, value.b];
  }

  set casterAlbedo(value: number | ArrayLike<number> | null) {
    const defines = this.material.defines as Record<string, string>;
    if (value === null) {
      if (!this.casterBounce) return;
      delete defines.LUMBRA_CASTER_BOUNCE;
      this.casterBounce = false;
      this.material.needsUpdate = true;
      return;
    }
    setAlbedoRgb((this.material.uniforms.lumbraCasterAlbedo as IUniform<Color>).value, value);
    if (this.casterBounce) return;
    defines.LUMBRA_CASTER_BOUNCE = '';
    this.casterBounce = true;
    this.material.needsUpdate = true;
  }

  /**
   * E_occ, the real surfaces' light on this surface (linear r, g, b in the estimate's irradiance
   * units; a copy), or null when the term is off. Set three finite numbers ≥ 0 (validated; the
   * catcher is unchanged when it throws), e.g. each time the estimate changes, or null to take
   * the term out. Changing the value is one uniform; switching the term on or off changes the
   * program, as for `casterAlbedo`. Off, the shader is exactly the one without the option.
   */
  get occluderIrradiance(): [number, number, number] | null {
    if (!this.occluderBounce) return null;
    const value = (this.material.uniforms.lumbraOccluderIrradiance as IUniform<Color>).value;
    return [value.r, value.g, value.b];
  }

  set occluderIrradiance(value: ArrayLike<number> | null) {
    const defines = this.material.defines as Record<string, string>;
    if (value === null) {
      if (!this.occluderBounce) return;
      delete defines.LUMBRA_OCCLUDER_BOUNCE;
      this.occluderBounce = false;
      this.material.needsUpdate = true;
      return;
    }
    setIrradianceRgb((this.material.uniforms.lumbraOccluderIrradiance as IUniform<Color>).value, value);
    if (this.occluderBounce) return;
    defines.LUMBRA_OCCLUDER_BOUNCE = '';
    this.occluderBounce = true;
    this.material.needsUpdate = true;
  }

  /** @internal Called by the rig's `update()`. */
  isSkyShadowStale(skyShadowVersion: number): boolean {
    if (!this.skyVisibilityMap) return false;
    this.updateWorldMatrix(true, false);
    return this.skyVisibilityMap.isStale(skyShadowVersion, this);
  }

  /** @internal Called by the rig's `update()`, between its offscreen passes. */
  updateSkyShadow(renderer: WebGLRenderer, rig: DaylightRig, skyShadowVersion: number): void {
    if (!this.skyVisibilityMap) return;
    this.updateWorldMatrix(true, false);
    const bounds = rig.shadowCasterBoundsWorld;
    this.skyVisibilityMap.update(
      renderer,
      this,
      skyShadowVersion,
      bounds.center,
      bounds.radius,
      rig.skyLightDirectionsWorldView,
      rig.skyLightCount,
    );
  }

  /** Frees its geometry (also one passed in options: the catcher owns it), material and map. */
  override dispose(): void {
    super.dispose();
    this.rig.removeSkyShadowDependent(this);
    this.skyVisibilityMap?.dispose();
    this.geometry.dispose();
    this.material.dispose();
    this.removeFromParent();
  }
}

/**
 * Writes one albedo or three, each a finite number in [0, 1], into `target`; else a RangeError
 * and `target` untouched. Allocates only to word the error.
 */
function setAlbedoRgb(target: Color, value: number | ArrayLike<number>): void {
  const single = typeof value === 'number';
  const ok = single
    ? isAlbedo(value)
    : value !== null &&
      typeof value === 'object' &&
      value.length === 3 &&
      isAlbedo(value[0]) &&
      isAlbedo(value[1]) &&
      isAlbedo(value[2]);
  if (!ok)
    throw new RangeError(
      `casterAlbedo ${JSON.stringify(single || value === null || value === undefined ? value : Array.from(value as ArrayLike<unknown>))} is not a number or three numbers in [0, 1]`,
    );
  if (single) target.setRGB(value, value, value);
  else target.setRGB(value[0]!, value[1]!, value[2]!);
}

/** Writes three finite numbers ≥ 0 into `target`; else a RangeError and `target` untouched. */
function setIrradianceRgb(target: Color, value: ArrayLike<number>): void {
  const ok =
    value !== null &&
    typeof value === 'object' &&
    value.length === 3 &&
    isIrradiance(value[0]) &&
    isIrradiance(value[1]) &&
    isIrradiance(value[2]);
  if (!ok)
    throw new RangeError(
      `occluderIrradiance ${JSON.stringify(value === null || typeof value !== 'object' ? value : Array.from(value as ArrayLike<unknown>))} is not three finite numbers ≥ 0`,
    );
  target.setRGB(value[0]!, value[1]!, value[2]!);
}

/** No allocation: the setter may run each time the estimate changes. */
function isIrradiance(x: unknown): x is number {
  return typeof x === 'number' && Number.isFinite(x) && x >= 0;
}

function isAlbedo(x: unknown): x is number {
  return typeof x === 'number' && Number.isFinite(x) && x >= 0 && x <= 1;
}

function clamp01(value: number): number {
  return Number.isFinite(value) ? Math.min(1, Math.max(0, value)) : 1;
}
