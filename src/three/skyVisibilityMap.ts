/**
 * A planar shadow catcher's baked sky visibility (see shaders/skyVisibilityMapShader.ts): an RG8
 * texture (the weighted and the geometric share) over the catcher's local xz-plane, re-baked by the rig's `update()` whenever the sky
 * shadows or the catcher have changed, and never otherwise.
 */
import {
  BufferGeometry,
  Float32BufferAttribute,
  LinearFilter,
  Matrix4,
  Mesh,
  OrthographicCamera,
  RGFormat,
  Scene,
  ShaderMaterial,
  UnsignedByteType,
  Vector2,
  Vector3,
  WebGLRenderTarget,
  type IUniform,
  type Object3D,
  type WebGLRenderer,
} from 'three';
import type { DaylightUniforms } from './daylightUniforms.js';
import { SKY_VISIBILITY_MAP_SHADER } from './shaders/skyVisibilityMapShader.js';

export interface SkyMapUniforms {
  [name: string]: IUniform;
  lumbraSkyVisibilityMap: IUniform<WebGLRenderTarget['texture']>;
  lumbraSkyMapCentreLocal: IUniform<Vector2>;
  lumbraSkyMapScale: IUniform<number>;
  /** Σ (n·l_i)⁺ for the catcher's normal (the plane is flat: one number). */
  lumbraSkyCosineSumBefore: IUniform<number>;
}

const inverse = new Matrix4();
const centreLocal = new Vector3();

export class SkyVisibilityMap {
  readonly target: WebGLRenderTarget;
  /** Shared by reference with the catcher's material. */
  readonly uniforms: SkyMapUniforms;
  private readonly material: ShaderMaterial;
  private readonly quad: Mesh;
  private readonly scene = new Scene();
  private readonly camera = new OrthographicCamera();
  private readonly catcherMatrix = new Matrix4();
  private readonly normalWorld = new Vector3();
  private bakedVersion = -1;

  constructor(sizePx: number, rigUniforms: DaylightUniforms) {
    this.target = new WebGLRenderTarget(sizePx, sizePx, {
      format: RGFormat,
      type: UnsignedByteType,
      minFilter: LinearFilter,
      magFilter: LinearFilter,
      generateMipmaps: false,
      depthBuffer: false,
    });
    this.target.texture.name = 'lumbra.skyVisibilityMap';
    this.uniforms = {
      lumbraSkyVisibilityMap: { value: this.target.texture },
      lumbraSkyMapCentreLocal: { value: new Vector2() },
      lumbraSkyMapScale: { value: 1 },
      lumbraSkyCosineSumBefore: { value: 0 },
    };
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new Float32BufferAttribute([-1, -1, 0, 3, -1, 0, -1, 3, 0], 3));
    this.material = new ShaderMaterial({
      name: SKY_VISIBILITY_MAP_SHADER.name,
      uniforms: {
        ...rigUniforms,
        ...this.uniforms,
        lumbraCatcherMatrixWorld: { value: this.catcherMatrix },
        lumbraCatcherNormalWorld: { value: this.normalWorld },
      },
      vertexShader: SKY_VISIBILITY_MAP_SHADER.vertexShader,
      fragmentShader: SKY_VISIBILITY_MAP_SHADER.fragmentShader,
      depthTest: false,
      depthWrite: false,
    });
    this.quad = new Mesh(geometry, this.material);
    this.quad.frustumCulled = false;
    this.scene.add(this.quad);
    this.scene.matrixWorldAutoUpdate = false;
  }

  /** True when `update` would re-bake. */
  isStale(skyShadowVersion: number, catcher: Object3D): boolean {
    return skyShadowVersion !== this.bakedVersion || !this.catcherMatrix.equals(catcher.matrixWorld);
  }

  /**
   * Re-bakes when the sky shadows (`skyShadowVersion`) or the catcher's pose changed. The warp is
   * centred under `casterCentreWorld`, scaled by `casterRadius` (0: no casters, any scale).
   * `directionsWorld`: the N sky lights (for Σ (n·l_i)⁺). Call between offscreen-pass brackets.
   */
  update(
    renderer: WebGLRenderer,
    catcher: Object3D,
    skyShadowVersion: number,
    casterCentreWorld: Vector3,
    casterRadius: number,
    directionsWorld: Float32Array,
    count: number,
  ): void {
    if (!this.isStale(skyShadowVersion, catcher)) return;
    this.bakedVersion = skyShadowVersion;
    this.catcherMatrix.copy(catcher.matrixWorld);
    // The plane's normal is its local +y: world normal = (M⁻ᵀ ŷ), normalised.
    inverse.copy(this.catcherMatrix).invert();
    const ie = inverse.elements;
    this.normalWorld.set(ie[1]!, ie[5]!, ie[9]!).normalize();
    centreLocal.copy(casterCentreWorld).applyMatrix4(inverse);
    this.uniforms.lumbraSkyMapCentreLocal.value.set(centreLocal.x, centreLocal.z);
    this.uniforms.lumbraSkyMapScale.value = casterRadius > 0 ? casterRadius : 1;
    let sum = 0;
    const n = this.normalWorld;
    for (let i = 0; i < count; i++)
      sum += Math.max(
        0,
        n.x * directionsWorld[3 * i]! + n.y * directionsWorld[3 * i + 1]! + n.z * directionsWorld[3 * i + 2]!,
      );
    this.uniforms.lumbraSkyCosineSumBefore.value = sum;
    this.target.viewport.set(0, 0, this.target.width, this.target.height);
    this.target.scissorTest = false;
    renderer.setRenderTarget(this.target);
    renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.target.dispose();
    this.quad.geometry.dispose();
    this.material.dispose();
  }
}
