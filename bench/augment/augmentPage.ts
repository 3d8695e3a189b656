/**
 * The page of the augmentation benchmark (bench/augment/run.ts drives it in headless Chromium):
 * renders one virtual object and its shadow over an object-free camera frame, from the frame's
 * own camera, with one configuration's renderer and light, and hands back the canvas's pixels.
 *
 * - `lumbra`: what the app draws (app/src/view/augmentedView.ts): VideoBackground, ShadowCatcher
 *   (3 m square under the object), DaylightRig with the row's options, the object's material
 *   extended by augmentMaterial, optionally a DaylightEnvironment as `scene.environment`; every
 *   shadow baked before the picture (a placed object).
 * - `three-typical`: a typical three.js set-up — the frame as `scene.background`, one shadowed
 *   DirectionalLight from the sun direction and a HemisphereLight, both at three.js's default
 *   colours and intensities, and a ShadowMaterial ground at opacity 0.8 (model-viewer's AR
 *   shadow is a grey ShadowMaterial of that kind); the renderer at three.js's defaults, which are
 *   lumbra's output settings too (sRGB output, no tone mapping).
 */
import {
  Color,
  DataTexture,
  DirectionalLight,
  HemisphereLight,
  LinearSRGBColorSpace,
  Mesh,
  MeshLambertMaterial,
  MeshStandardMaterial,
  NearestFilter,
  PerspectiveCamera,
  PlaneGeometry,
  RGBAFormat,
  Scene,
  ShadowMaterial,
  SphereGeometry,
  SRGBColorSpace,
  UnsignedByteType,
  type Material,
  type WebGLRenderer,
} from 'three';
import {
  augmentMaterial,
  DaylightEnvironment,
  DaylightRig,
  ShadowCatcher,
  VideoBackground,
  type DaylightEnvironmentOptions,
  type DaylightRigOptions,
  type ShadowCatcherOptions,
} from '../../src/three/index.js';
import {
  createTestRenderer,
  destroyTestRenderer,
  publishScenarios,
  readCanvasRgba8,
  reportPageError,
} from '../../test/browser/pages/pageTools.js';

type Rgb = [number, number, number];

/** The app's catcher side (app/src/view/augmentedView.ts CATCHER_SIZE_M). */
const CATCHER_SIZE_M = 3;

export interface PageObject {
  center: Rgb;
  radiusM: number;
  /** Linear RGB albedo. */
  albedo: Rgb;
  roughness: number;
  metalness: number;
  model: 'lambert' | 'standard';
}

export type PageRender =
  | {
      kind: 'lumbra';
      rig?: Partial<DaylightRigOptions>;
      catcher?: ShadowCatcherOptions;
      /** The catcher's `casterAlbedo`: the object's diffuse albedo, albedo·(1 − metalness). */
      casterBounce?: boolean;
      /** A DaylightEnvironment as `scene.environment` (the estimate's sky and ground, specular). */
      environment?: Partial<DaylightEnvironmentOptions>;
    }
  | { kind: 'three-typical' };

export interface AugmentArgs {
  width: number;
  height: number;
  /** The object-free frame, 8-bit sRGB RGBA, rows bottom to top (GL order), base64. */
  frameRgbaBase64: string;
  /** Camera to world, column-major (three.js Matrix4.elements), camera looking down −z. */
  worldFromCamera: number[];
  /** fy in px (the principal point is the image's centre). */
  focalYPx: number;
  object: PageObject;
  render: PageRender;
  /** The catcher's `occluderIrradiance` (the real surfaces' light), for rows that give it … */
  occluderIrradiance?: Rgb;
  /** … and its `skyVisibilityBefore`: the sky those surfaces leave where the object stands. */
  catcherSkyVisibility?: number;
  /** E⊥sun, E⊥sky (camera-linear) and ŝ (world). */
  daylight: {
    sunIrradiance: Rgb;
    skyIrradiance: Rgb;
    sunDirectionWorld: Rgb;
    /** The lit and shadow patches' radiance (the estimate's), for the rig's groundBounce. */
    groundRadianceLit?: Rgb;
    groundRadianceShadow?: Rgb;
  };
}

export interface AugmentPageScenarios {
  /** The composite's pixels, 8-bit sRGB RGBA, rows bottom to top, base64. */
  augment(args: AugmentArgs): string;
}

function fromBase64(text: string): Uint8Array {
  const binary = atob(text);
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
  return out;
}

function toBase64(bytes: ArrayLike<number>): string {
  let binary = '';
  const chunk = 0x8000;
  for (let i = 0; i < bytes.length; i += chunk)
    binary += String.fromCharCode(
      ...Array.from({ length: Math.min(chunk, bytes.length - i) }, (_, k) => bytes[i + k]!),
    );
  return btoa(binary);
}

function frameTexture(args: AugmentArgs): DataTexture {
  const texture = new DataTexture(
    fromBase64(args.frameRgbaBase64),
    args.width,
    args.height,
    RGBAFormat,
    UnsignedByteType,
  );
  texture.colorSpace = SRGBColorSpace;
  // Screen and frame have the same size: one texel per pixel, read exactly.
  texture.minFilter = NearestFilter;
  texture.magFilter = NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return texture;
}

function frameCamera(args: AugmentArgs): PerspectiveCamera {
  const fovYDeg = (2 * Math.atan(args.height / 2 / args.focalYPx) * 180) / Math.PI;
  const camera = new PerspectiveCamera(fovYDeg, args.width / args.height, 0.05, 200);
  camera.matrix.fromArray(args.worldFromCamera);
  camera.matrix.decompose(camera.position, camera.quaternion, camera.scale);
  camera.updateMatrixWorld(true);
  return camera;
}

function objectMesh(o: PageObject): Mesh<SphereGeometry, Material> {
  const color = new Color().setRGB(o.albedo[0], o.albedo[1], o.albedo[2], LinearSRGBColorSpace);
  const material =
    o.model === 'lambert'
      ? new MeshLambertMaterial({ color })
      : new MeshStandardMaterial({ color, roughness: o.roughness, metalness: o.metalness });
  const mesh = new Mesh(new SphereGeometry(o.radiusM, 128, 96), material as Material);
  mesh.position.fromArray(o.center);
  mesh.castShadow = true;
  mesh.updateMatrixWorld(true);
  return mesh;
}

function renderLumbra(
  renderer: WebGLRenderer,
  args: AugmentArgs,
  options: Extract<PageRender, { kind: 'lumbra' }>,
): () => void {
  const texture = frameTexture(args);
  const rig = new DaylightRig(options.rig ?? {});
  rig.setDaylight(args.daylight);
  const background = new VideoBackground(texture);
  const o = args.object;
  const catcher = new ShadowCatcher(rig, background, {
    size: CATCHER_SIZE_M,
    ...(options.casterBounce ? { casterAlbedo: o.albedo.map((a) => a * (1 - o.metalness)) } : {}),
    ...(args.occluderIrradiance ? { occluderIrradiance: args.occluderIrradiance } : {}),
    ...(args.catcherSkyVisibility !== undefined ? { skyVisibilityBefore: args.catcherSkyVisibility } : {}),
    ...options.catcher,
  });
  const mesh = objectMesh(args.object);
  mesh.receiveShadow = true;
  augmentMaterial(mesh.material, rig);
  catcher.position.set(args.object.center[0], 0, args.object.center[2]);
  catcher.updateMatrixWorld(true);
  rig.shadowCasters = mesh;
  const scene = new Scene();
  scene.add(rig, background, catcher, mesh);
  const environment = options.environment ? new DaylightEnvironment(rig, options.environment) : null;
  // A placed object: every shadow tile baked (and the catcher's sky map with them) first.
  for (let i = 0; i < 64; i++) {
    rig.update(renderer, Infinity);
    if (rig.pendingSkyShadowTiles === 0) break;
  }
  if (rig.pendingSkyShadowTiles !== 0) throw new Error('the sky shadows did not finish baking');
  rig.update(renderer, Infinity);
  if (environment) {
    environment.update(renderer);
    scene.environment = environment.texture;
  }
  renderer.render(scene, frameCamera(args));
  return () => {
    environment?.dispose();
    mesh.geometry.dispose();
    mesh.material.dispose();
    catcher.dispose();
    background.dispose();
    rig.dispose();
    texture.dispose();
  };
}

function renderThreeTypical(renderer: WebGLRenderer, args: AugmentArgs): () => void {
  const texture = frameTexture(args);
  renderer.shadowMap.enabled = true;
  const scene = new Scene();
  scene.background = texture;
  const mesh = objectMesh(args.object);
  const [cx, cy, cz] = args.object.center;
  const s = args.daylight.sunDirectionWorld;
  const sun = new DirectionalLight(); // white, intensity 1 (three.js defaults)
  sun.position.set(cx + 5 * s[0], cy + 5 * s[1], cz + 5 * s[2]);
  sun.target.position.set(cx, cy, cz);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  const cam = sun.shadow.camera;
  cam.left = cam.bottom = -1.5;
  cam.right = cam.top = 1.5;
  cam.near = 0.1;
  cam.far = 10;
  cam.updateProjectionMatrix();
  const hemisphere = new HemisphereLight(); // sky and ground white, intensity 1 (defaults)
  const ground = new Mesh(
    new PlaneGeometry(CATCHER_SIZE_M, CATCHER_SIZE_M).rotateX(-Math.PI / 2),
    new ShadowMaterial({ opacity: 0.8 }),
  );
  ground.position.set(cx, 0, cz);
  ground.receiveShadow = true;
  scene.add(sun, sun.target, hemisphere, ground, mesh);
  renderer.render(scene, frameCamera(args));
  return () => {
    mesh.geometry.dispose();
    mesh.material.dispose();
    ground.geometry.dispose();
    ground.material.dispose();
    sun.dispose();
    hemisphere.dispose();
    texture.dispose();
    renderer.shadowMap.enabled = false;
  };
}

const scenarios: AugmentPageScenarios = {
  augment(args) {
    const renderer = createTestRenderer(args.width, args.height);
    try {
      const dispose =
        args.render.kind === 'lumbra'
          ? renderLumbra(renderer, args, args.render)
          : renderThreeTypical(renderer, args);
      const pixels = readCanvasRgba8(renderer);
      dispose();
      return toBase64(pixels);
    } finally {
      destroyTestRenderer(renderer);
    }
  },
};

try {
  publishScenarios(scenarios as unknown as Record<string, (args: never) => unknown>);
} catch (error) {
  reportPageError(error);
}
