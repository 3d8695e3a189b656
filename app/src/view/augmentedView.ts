/**
 * The picture: the camera frame behind everything (VideoBackground), the real ground as a
 * ShadowCatcher (Eq. 15), the placed object lit by the DaylightRig (Eq. 14), and the tapped
 * patches as outlines with their sky visibility V beside them (patchLabels.ts). One WebGLRenderer; its context is shared with the patch sampler.
 *
 * Where real surfaces are known as planes (a version 3 recording's, AR's detected ones), the
 * catcher also takes their light at the object's foot, E_occ = π·Σ F_i·L_i (its
 * `occluderIrradiance`; src/estimate/occluderIrradiance.ts), and the sky they hide there is
 * taken out of its "before" (`skyVisibilityBefore` = 1 − Σ F_i): each plane face modelled as a
 * Lambertian surface of albedo DEFAULT_SURFACE_ALBEDO under the estimate (faces measured in the
 * frame are left out here). The form factors are recomputed when the object moves or the planes
 * change, the radiance when the estimate does. Without planes the term is off: the plain catcher.
 *
 * Frames arrive as textures whose row 0 is the image's top (ImageBitmaps and video elements
 * uploaded without a flip), so the background's uv transform turns screen v upside down. A
 * recorded or camera frame is uploaded once, by the sampler's FrameUploader, and drawn from that
 * same texture (an ExternalTexture holding sRGB bytes, decoded in the shader as a WebXR camera
 * image is): one upload per frame for the picture and the measurement, not two.
 */
import {
  BufferGeometry,
  ExternalTexture,
  Float32BufferAttribute,
  LineBasicMaterial,
  LineLoop,
  NoToneMapping,
  Scene,
  SRGBColorSpace,
  Texture,
  Vector3,
  WebGLRenderer,
  type Object3D,
} from 'three';
import {
  DEFAULT_SURFACE_ALBEDO,
  manifestPolygons,
  OccluderIrradianceAt,
  patchPolygonWorld,
  type GroundPlane,
  type RecordingPlane,
  type SurfaceLight,
  type PatchLabel,
  type PatchShape,
  type Vec3,
} from '../../../src/index.js';
import { DaylightRig, ShadowCatcher, VideoBackground, type DaylightInput } from '../../../src/three/index.js';
import { FrameCamera } from './frameCamera.js';
import { PatchLabels } from './patchLabels.js';
import { meanDiffuseAlbedo } from './objectAlbedo.js';
import { SceneObject } from './sceneObject.js';

/** Side of the shadow catcher around the object, metres: the object's shadow at a low sun fits. */
export const CATCHER_SIZE_M = 3;
const PATCH_COLOURS: Record<PatchLabel, number> = { lit: 0xffd24a, shadow: 0x4ab4ff };
const UP = new Vector3(0, 1, 0);

export interface AugmentedViewOptions {
  skyLightCount: number;
}

export class AugmentedView {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera = new FrameCamera();
  readonly rig: DaylightRig;
  readonly background: VideoBackground;
  readonly catcher: ShadowCatcher;
  readonly object: SceneObject;
  /** The frame texture: the sampler's uploaded frame (FrameUploader's texture), set each frame. */
  readonly frameTexture = new ExternalTexture();
  private readonly patchOutlines: LineLoop[] = [];
  /** Each outlined patch's V (the sampler's), over its outline. */
  readonly patchLabels = new PatchLabels();
  private compiled = false;
  private compiling: Promise<void> | null = null;
  private readonly groundNormal = new Vector3(0, 1, 0);
  private readonly groundPoint = new Vector3();
  private readonly casterAlbedo: Vec3 = [0, 0, 0];
  /** The planes' light at the object's foot (null planes: the term is off). */
  private readonly surfaces = new OccluderIrradianceAt();
  private planes: readonly RecordingPlane[] | null = null;
  private planesKnown = false;
  private occluderLightOn = true;
  private readonly objectFoot: Vec3 = [0, 0, 0];
  /** Whether placeObject has given the foot (AR: planes may come before the object's tap). */
  private objectPlaced = false;
  private readonly groundNormalWorld: Vec3 = [0, 1, 0];
  private readonly occluderIrradiance: Vec3 = [0, 0, 0];
  /** The last estimate's light for the modelled faces (copies); hasLight false before one. */
  private hasLight = false;
  private readonly light: SurfaceLight & {
    sunIrradiance: Vec3;
    skyIrradiance: Vec3;
    sunDirectionWorld: Vec3;
    groundRadianceLit: Vec3;
    groundRadianceShadow: Vec3;
  } = {
    sunIrradiance: [0, 0, 0],
    skyIrradiance: [0, 0, 0],
    sunDirectionWorld: [0, 1, 0],
    groundRadianceLit: [0, 0, 0],
    groundRadianceShadow: [0, 0, 0],
  };

  constructor(canvas: HTMLCanvasElement, options: AugmentedViewOptions) {
    this.renderer = new WebGLRenderer({
      canvas,
      antialias: false,
      alpha: false,
      powerPreference: 'high-performance',
    });
    this.renderer.outputColorSpace = SRGBColorSpace; // encode once, on output
    this.renderer.toneMapping = NoToneMapping; // keep the camera's linear units
    this.renderer.setPixelRatio(1);
    this.rig = new DaylightRig({ skyLightCount: options.skyLightCount });
    // sRGB bytes, not marked: the background and the catcher decode them in the shader.
    this.background = new VideoBackground(this.frameTexture, { decode: 'shader' });
    // Screen uv (origin bottom left) → texture uv (row 0 = image top): v ↦ 1 − v.
    this.background.videoUniforms.lumbraVideoUvTransform.value.set(1, 0, 0, 0, -1, 1, 0, 0, 1);
    // The bounce term is compiled in from the start (albedo 0 adds nothing) so that each object
    // placed sets a uniform only (setObjectContent), never a new program mid-session.
    this.catcher = new ShadowCatcher(this.rig, this.background, { size: CATCHER_SIZE_M, casterAlbedo: 0 });
    this.object = new SceneObject(this.rig);
    this.rig.shadowCasters = this.object;
    this.scene.add(this.background, this.rig, this.catcher, this.object, this.patchLabels.group);
  }

  get gl(): WebGL2RenderingContext {
    return this.renderer.getContext() as WebGL2RenderingContext;
  }

  /** The canvas's drawing size, CSS px = device px (pixel ratio 1 keeps software GPUs fast). */
  setSize(width: number, height: number): void {
    this.renderer.setSize(width, height, true);
  }

  /** Shows a new frame: a texture of 8-bit sRGB codes, rows top-down (FrameUploader's). */
  setFrameTexture(texture: WebGLTexture | null): void {
    this.frameTexture.sourceTexture = texture;
  }

  /**
   * What is behind the scene. 'frames': the frame texture (recorded frames, the camera mode's
   * video: rows top-down, sRGB-marked). A texture: a raw WebXR camera image (sRGB bytes decoded in
   * the shader, rows bottom-up as the screen's). 'passthrough': nothing (WebXR without camera
   * pixels: the platform's camera view shows through a transparent canvas; no catcher, which would
   * need the pixels).
   */
  setBackdrop(backdrop: 'frames' | 'passthrough' | Texture): void {
    const background = this.background;
    const camera = backdrop instanceof Texture;
    background.texture = camera ? backdrop : this.frameTexture;
    background.decode = 'shader';
    if (camera) background.videoUniforms.lumbraVideoUvTransform.value.identity();
    else background.videoUniforms.lumbraVideoUvTransform.value.set(1, 0, 0, 0, -1, 1, 0, 0, 1);
    background.visible = backdrop !== 'passthrough';
    this.catcher.visible = backdrop !== 'passthrough';
    this.renderer.setClearAlpha(backdrop === 'passthrough' ? 0 : 1);
  }

  /** The real ground: the catcher lies on it, and placements land on it. */
  setGroundPlane(plane: GroundPlane): void {
    this.groundPoint.fromArray(plane.point);
    this.groundNormal.fromArray(plane.normal).normalize();
    this.catcher.quaternion.setFromUnitVectors(UP, this.groundNormal);
  }

  /** Puts the object's foot at `pointWorld` on the ground, and the catcher under it. */
  placeObject(pointWorld: Readonly<Vec3>): void {
    this.object.position.fromArray(pointWorld);
    this.object.quaternion.setFromUnitVectors(UP, this.groundNormal);
    this.catcher.position.copy(this.object.position);
    this.object.updateMatrixWorld(true);
    this.catcher.updateMatrixWorld(true);
    this.rig.invalidateShadows();
    for (let c = 0; c < 3; c++) this.objectFoot[c] = pointWorld[c]!;
    this.objectPlaced = true;
    this.updateOccluderLight();
  }

  /**
   * The real surfaces known as planes (world polygons; a new array when they change), or null /
   * none: the catcher's planes' light is then off (the plain catcher). Allocates: on change only.
   */
  setPlanes(planes: readonly RecordingPlane[] | null): void {
    if (planes === this.planes) return;
    this.planes = planes;
    this.planesKnown = planes !== null && planes.length > 0;
    this.surfaces.setPolygons(this.planesKnown ? manifestPolygons({ planes: [...planes!] }) : []);
    this.updateOccluderLight();
  }

  /**
   * The estimate the planes' faces are modelled under (copied), or null before one (E_occ 0 then,
   * where planes are known). Per estimate: no allocation.
   */
  setSurfaceLight(light: SurfaceLight | null): void {
    this.hasLight = light !== null;
    if (light) {
      const l = this.light;
      for (let c = 0; c < 3; c++) {
        l.sunIrradiance[c] = light.sunIrradiance[c]!;
        l.skyIrradiance[c] = light.skyIrradiance[c]!;
        l.sunDirectionWorld[c] = light.sunDirectionWorld[c]!;
        l.groundRadianceLit[c] = light.groundRadianceLit[c]!;
        l.groundRadianceShadow[c] = light.groundRadianceShadow[c]!;
      }
    }
    this.updateOccluderLight();
  }

  /** Switches the planes' light off (false: the plain catcher, as without planes) or back on. */
  setOccluderLightOn(on: boolean): void {
    this.occluderLightOn = on;
    this.updateOccluderLight();
  }

  /** The catcher's E_occ from the planes, the object's foot and the last estimate. */
  private updateOccluderLight(): void {
    if (!this.planesKnown || !this.occluderLightOn || !this.objectPlaced) {
      this.catcher.occluderIrradiance = null;
      this.catcher.skyVisibilityBefore = 1;
      return;
    }
    const n = this.groundNormalWorld;
    n[0] = this.groundNormal.x;
    n[1] = this.groundNormal.y;
    n[2] = this.groundNormal.z;
    this.surfaces.setPoint(this.objectFoot, n);
    const e = this.occluderIrradiance;
    if (this.hasLight) this.surfaces.irradiance(this.light, DEFAULT_SURFACE_ALBEDO, e);
    else e[0] = e[1] = e[2] = 0;
    // Light is never negative: a channel an odd estimate (a negative patch mean) drives below 0
    // adds nothing rather than making the catcher throw.
    for (let c = 0; c < 3; c++) if (!(e[c]! >= 0) || !Number.isFinite(e[c]!)) e[c] = 0;
    this.catcher.occluderIrradiance = e;
    // The sky the planes hide is what their light replaces: V*_s = 1 − Σ F_i before the object
    // (as bench/augment's catcher rows; else the hidden sky would be counted twice).
    this.catcher.skyVisibilityBefore = Math.max(0, 1 - this.surfaces.blocked);
  }

  setObjectContent(object: Object3D, scale = 1): void {
    object.scale.multiplyScalar(scale);
    this.object.setContent(object);
    // The catcher's bounce light takes the object's own albedo (objectAlbedo.ts); 0 for an
    // object with no coloured mesh (no bounce rather than a guessed one).
    this.catcher.casterAlbedo = meanDiffuseAlbedo(object, this.casterAlbedo) ?? 0;
  }

  /**
   * The patches as outlines on the ground (lit yellow, shadow blue), each with its V
   * (`patchLabels`, fed by the render loop from the sampler). Allocates: on change only.
   */
  setPatchOutlines(patches: readonly { id: string; label: PatchLabel; shape: PatchShape }[]): void {
    this.patchLabels.setPatches(patches, PATCH_COLOURS);
    for (const line of this.patchOutlines) {
      line.geometry.dispose();
      (line.material as LineBasicMaterial).dispose();
      line.removeFromParent();
    }
    this.patchOutlines.length = 0;
    for (const patch of patches) {
      const polygon = patchPolygonWorld(patch.shape, 48);
      const geometry = new BufferGeometry();
      // Lifted 3 mm off the ground so the catcher does not hide it.
      geometry.setAttribute(
        'position',
        new Float32BufferAttribute(
          polygon.flatMap((p) => [p[0], p[1] + 0.003, p[2]]),
          3,
        ),
      );
      const line = new LineLoop(geometry, new LineBasicMaterial({ color: PATCH_COLOURS[patch.label] }));
      this.patchOutlines.push(line);
      this.scene.add(line);
    }
  }

  /** Moves outline `index` by `offsetWorld` metres from where it was drawn (its anchor moved). */
  setPatchOutlineOffset(index: number, offsetWorld: Readonly<Vec3>): void {
    this.patchOutlines[index]?.position.fromArray(offsetWorld);
    this.patchLabels.setOffset(index, offsetWorld);
  }

  /** Where the ray from the camera through pixel (u, v) of the frame meets the ground, or null. */
  groundPointAtPixel(u: number, v: number, width: number, height: number, target: Vec3): Vec3 | null {
    const ndc = new Vector3((2 * u) / width - 1, 1 - (2 * v) / height, 0.5).unproject(this.camera);
    const origin = this.camera.position;
    const direction = ndc.sub(origin).normalize();
    const denominator = direction.dot(this.groundNormal);
    if (Math.abs(denominator) < 1e-6) return null;
    const t = this.groundPoint.clone().sub(origin).dot(this.groundNormal) / denominator;
    if (!(t > 0)) return null;
    const hit = origin.clone().addScaledVector(direction, t);
    target[0] = hit.x;
    target[1] = hit.y;
    target[2] = hit.z;
    return target;
  }

  setDaylight(daylight: DaylightInput, sunDirectionWorld: Readonly<Vec3>): void {
    this.rig.setDaylight(daylight);
    this.rig.setSunDirectionWorld(sunDirectionWorld[0], sunDirectionWorld[1], sunDirectionWorld[2]);
  }

  /**
   * Draws the picture; false while the scene's shaders are still compiling. The first call starts
   * compiling them without blocking the page (three.js's compileAsync: KHR_parallel_shader_compile
   * where the browser has it), so the page keeps running — fetching, decoding and measuring the
   * first frames — instead of waiting for the compiler (0.35–0.45 s of the start on SwiftShader,
   * bench/sampling-startup.bench.ts).
   */
  render(): boolean {
    if (!this.compiled) {
      this.compiling ??= this.renderer.compileAsync(this.scene, this.camera).then(
        () => void (this.compiled = true),
        () => void (this.compiled = true),
      );
      return false;
    }
    this.rig.update(this.renderer);
    this.renderer.render(this.scene, this.camera);
    return true;
  }

  dispose(): void {
    this.setPatchOutlines([]);
    this.patchLabels.dispose();
    this.object.dispose();
    this.catcher.dispose();
    this.background.dispose();
    this.rig.dispose();
    this.frameTexture.dispose();
    this.renderer.dispose();
  }
}
