/**
 * Scenes for test/three/*.test.ts, run in the page (real WebGL2 on SwiftShader). Each scenario
 * builds its renderer and scene, renders, reads the pixels back, frees everything and returns
 * plain numbers; the tests compute the expected values (analytic, in Node) and compare.
 *
 * Views are top-down orthographic unless said: camera above the origin looking down, screen up
 * = −z (north), so pixel (px, py) (rows bottom to top) sees world x = −h + (px + ½)·2h/W,
 * z = h − (py + ½)·2h/H.
 */
import {
  BoxGeometry,
  Color,
  DataTexture,
  DoubleSide,
  FloatType,
  InstancedMesh,
  LinearSRGBColorSpace,
  Mesh,
  MeshLambertMaterial,
  MeshStandardMaterial,
  NoColorSpace,
  OrthographicCamera,
  PerspectiveCamera,
  PlaneGeometry,
  RGBAFormat,
  Scene,
  SphereGeometry,
  SRGBColorSpace,
  UnsignedByteType,
  type Camera,
  type Material,
  type WebGLRenderer,
} from 'three';
import { augmentMaterial, DaylightRig, ShadowCatcher, VideoBackground } from '../../../src/three/index.js';
import {
  createFloatTarget,
  createTestRenderer,
  destroyTestRenderer,
  publishScenarios,
  readCanvasRgba8,
  readTargetFloats,
  reportPageError,
} from './pageTools.js';

type Rgb = [number, number, number];

function topDownCamera(halfWidth: number): OrthographicCamera {
  const camera = new OrthographicCamera(-halfWidth, halfWidth, halfWidth, -halfWidth, 0.1, 100);
  camera.position.set(0, 20, 0);
  camera.up.set(0, 0, -1);
  camera.lookAt(0, 0, 0);
  camera.updateMatrixWorld();
  return camera;
}

/** Collects shader compile and link errors instead of only logging them. */
function captureShaderErrors(renderer: WebGLRenderer): string[] {
  const errors: string[] = [];
  renderer.debug.checkShaderErrors = true;
  renderer.debug.onShaderError = (gl, program, vertexShader, fragmentShader) => {
    errors.push(
      [gl.getProgramInfoLog(program), gl.getShaderInfoLog(vertexShader), gl.getShaderInfoLog(fragmentShader)]
        .filter(Boolean)
        .join('\n'),
    );
  };
  return errors;
}

function glErrors(renderer: WebGLRenderer): number[] {
  const gl = renderer.getContext();
  const errors: number[] = [];
  for (let e = gl.getError(); e !== gl.NO_ERROR && errors.length < 8; e = gl.getError()) errors.push(e);
  return errors;
}

/** A solid sRGB 8-bit "video" frame, or a gradient when `rgb8` is null. */
function videoTexture(width: number, height: number, rgb8: Rgb | null): DataTexture {
  const data = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = 4 * (y * width + x);
      data[i] = rgb8 ? rgb8[0] : Math.round((255 * x) / (width - 1));
      data[i + 1] = rgb8 ? rgb8[1] : Math.round((255 * y) / (height - 1));
      data[i + 2] = rgb8 ? rgb8[2] : (7 * x + 13 * y) % 256;
      data[i + 3] = 255;
    }
  }
  const texture = new DataTexture(data, width, height, RGBAFormat, UnsignedByteType);
  texture.colorSpace = SRGBColorSpace;
  texture.needsUpdate = true;
  return texture;
}

/** Mean RGBA8 over a (2k)×(2k) block at the canvas centre. */
function centreBlock(pixels: number[], width: number, height: number, k: number): Rgb {
  const acc: Rgb = [0, 0, 0];
  let n = 0;
  for (let y = height / 2 - k; y < height / 2 + k; y++) {
    for (let x = width / 2 - k; x < width / 2 + k; x++) {
      for (let c = 0; c < 3; c++) acc[c] = acc[c]! + pixels[4 * (y * width + x) + c]!;
      n++;
    }
  }
  return acc.map((v) => v / n) as Rgb;
}

interface DaylightArgs {
  sunIrradiance: Rgb;
  skyIrradiance: Rgb;
  sunDirectionWorld: Rgb;
  skyLightCount: number;
}

const scenarios = {
  /** A level plane of albedo ρ under the rig, no casters; the centre pixels, sRGB 8-bit. */
  planeUnderRig(args: DaylightArgs & { albedo: Rgb; material: 'lambert' | 'standard' }) {
    const size = 64;
    const renderer = createTestRenderer(size, size);
    const errors = captureShaderErrors(renderer);
    const rig = new DaylightRig({ skyLightCount: args.skyLightCount });
    rig.setDaylight(args);
    const color = new Color().setRGB(...args.albedo, LinearSRGBColorSpace);
    const material: Material =
      args.material === 'lambert'
        ? new MeshLambertMaterial({ color })
        : new MeshStandardMaterial({ color, roughness: 1, metalness: 0 });
    augmentMaterial(material, rig);
    const plane = new Mesh(new PlaneGeometry(4, 4).rotateX(-Math.PI / 2), material);
    const scene = new Scene();
    scene.add(rig, plane);
    const camera = topDownCamera(1);
    renderer.render(scene, camera); // before the rig's first update: must draw, without GL errors
    rig.update(renderer);
    renderer.render(scene, camera);
    const pixels = readCanvasRgba8(renderer);
    const result = {
      centre: centreBlock(pixels, size, size, 4),
      shaderErrors: errors,
      glErrors: glErrors(renderer),
    };
    plane.geometry.dispose();
    material.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return result;
  },

  /**
   * The video background and a catcher seen in perspective, nothing on the catcher: the canvas
   * and the video frame, both sRGB 8-bit, full frame.
   */
  catcherIdentity(args: DaylightArgs & { switchToRawVideo?: boolean }) {
    const width = 96;
    const height = 72;
    const renderer = createTestRenderer(width, height);
    const errors = captureShaderErrors(renderer);
    const rig = new DaylightRig({ skyLightCount: args.skyLightCount });
    rig.setDaylight(args);
    const video = videoTexture(width, height, null);
    const background = new VideoBackground(video);
    const catcher = new ShadowCatcher(rig, background, { size: 3 });
    const scene = new Scene();
    scene.add(rig, background, catcher);
    const camera = new PerspectiveCamera(60, width / height, 0.1, 50);
    camera.position.set(0.4, 1.6, 2.2);
    camera.lookAt(0, 0, 0);
    rig.update(renderer);
    renderer.render(scene, camera);
    if (args.switchToRawVideo) {
      // The same bytes as a raw texture (no sRGB sampler: a WebXR camera image), decoded in the
      // shaders after a switch of the background's decode, which the catcher must follow.
      video.colorSpace = NoColorSpace;
      video.needsUpdate = true;
      background.decode = 'shader';
      renderer.render(scene, camera);
    }
    const pixels = readCanvasRgba8(renderer);
    // Again without the background, on black: where the catcher draws, it alone shows the video.
    background.visible = false;
    renderer.setClearColor(0x000000, 1);
    renderer.render(scene, camera);
    const catcherOnly = readCanvasRgba8(renderer);
    const result = {
      width,
      height,
      pixels,
      catcherOnly,
      video: Array.from(video.image.data as Uint8Array),
      shaderErrors: errors,
      glErrors: glErrors(renderer),
    };
    catcher.dispose();
    background.dispose();
    video.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return result;
  },

  /**
   * A small sphere high up along ŝ, so that its sun shadow is centred on the origin of the
   * catcher and no sky light's ray from there meets it. Returns the centre pixels, sRGB 8-bit.
   */
  catcherUnderSunShadow(
    args: DaylightArgs & { video8: Rgb; occluderRadius: number; occluderDistance: number },
  ) {
    const size = 64;
    const renderer = createTestRenderer(size, size);
    const errors = captureShaderErrors(renderer);
    const rig = new DaylightRig({ skyLightCount: args.skyLightCount });
    rig.setDaylight(args);
    const video = videoTexture(size, size, args.video8);
    const background = new VideoBackground(video);
    const catcher = new ShadowCatcher(rig, background, { size: 2 });
    const occluderMaterial = new MeshLambertMaterial();
    const occluder = new Mesh(new SphereGeometry(args.occluderRadius, 24, 12), occluderMaterial);
    occluder.castShadow = true;
    const [sx, sy, sz] = args.sunDirectionWorld;
    const norm = Math.hypot(sx, sy, sz);
    occluder.position.set(
      (sx / norm) * args.occluderDistance,
      (sy / norm) * args.occluderDistance,
      (sz / norm) * args.occluderDistance,
    );
    rig.shadowCasters = occluder;
    const scene = new Scene();
    scene.add(rig, background, catcher, occluder);
    const camera = topDownCamera(0.25);
    rig.update(renderer, Infinity);
    renderer.render(scene, camera);
    const pixels = readCanvasRgba8(renderer);
    const result = {
      centre: centreBlock(pixels, size, size, 2),
      shaderErrors: errors,
      glErrors: glErrors(renderer),
    };
    occluder.geometry.dispose();
    occluderMaterial.dispose();
    catcher.dispose();
    background.dispose();
    video.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return result;
  },

  /**
   * Sky only (E⊥sun = 0, E⊥sky = π, so a white Lambertian surface renders its sky visibility):
   * a sphere of radius R resting on a catcher, seen from above, into a float target; the catcher's
   * video is 1.0 (linear), so it renders its Eq. 15 ratio. One float (red) per pixel, for each N.
   */
  skyOcclusion(args: {
    skyLightCounts: number[];
    radius: number;
    halfWidth: number;
    size: number;
    skyVisibilityMapSizePx?: number;
    instanced?: boolean;
    /** The catcher's casterAlbedo option (absent: not set). */
    casterAlbedo?: number | Rgb;
    /**
     * After the renders above, for each entry: `catcher.casterAlbedo` set to it, then one more
     * render at the last sky light count (appended to `images`).
     */
    casterAlbedoAfterwards?: (number | Rgb | null)[];
    /** The catcher's occluderIrradiance option (absent: not set). */
    occluderIrradiance?: Rgb;
    /** As casterAlbedoAfterwards, for `catcher.occluderIrradiance` (after those). */
    occluderIrradianceAfterwards?: (Rgb | null)[];
    /** The video's linear value (default 1). */
    video?: number;
  }) {
    const size = args.size;
    const renderer = createTestRenderer(size, size);
    const errors = captureShaderErrors(renderer);
    const target = createFloatTarget(size, size);
    const rig = new DaylightRig({ skyLightCount: args.skyLightCounts[0]! });
    rig.setDaylight({
      sunIrradiance: [0, 0, 0],
      skyIrradiance: [Math.PI, Math.PI, Math.PI],
      sunDirectionWorld: [0.3, 0.8, -0.5],
    });
    const v = args.video ?? 1;
    const white = new Float32Array([v, v, v, 1]);
    const video = new DataTexture(white, 1, 1, RGBAFormat, FloatType);
    video.colorSpace = LinearSRGBColorSpace;
    video.needsUpdate = true;
    const background = new VideoBackground(video);
    const catcher = new ShadowCatcher(rig, background, {
      size: 4 * args.halfWidth,
      ...(args.casterAlbedo === undefined ? {} : { casterAlbedo: args.casterAlbedo }),
      ...(args.occluderIrradiance === undefined ? {} : { occluderIrradiance: args.occluderIrradiance }),
      ...(args.skyVisibilityMapSizePx === undefined
        ? {}
        : { skyVisibilityMapSizePx: args.skyVisibilityMapSizePx }),
    });
    const sphereMaterial = new MeshLambertMaterial({ color: 0xffffff });
    augmentMaterial(sphereMaterial, rig);
    // As an InstancedMesh (one instance) the caster takes the atlas's pass-per-tile path.
    const sphereGeometry = new SphereGeometry(args.radius, 96, 48);
    const sphere = args.instanced
      ? new InstancedMesh(sphereGeometry, sphereMaterial, 1)
      : new Mesh(sphereGeometry, sphereMaterial);
    sphere.position.set(0, args.radius, 0);
    sphere.castShadow = true;
    rig.shadowCasters = sphere;
    const scene = new Scene();
    scene.add(rig, background, catcher, sphere);
    const camera = topDownCamera(args.halfWidth);
    const images: {
      skyLightCount: number;
      red: number[];
      programs: number;
      casterAlbedo: Rgb | null;
      occluderIrradiance: Rgb | null;
    }[] = [];
    const draw = (count: number): void => {
      rig.skyLightCount = count;
      rig.update(renderer, Infinity);
      renderer.setRenderTarget(target);
      renderer.render(scene, camera);
      const rgba = readTargetFloats(renderer, target);
      images.push({
        skyLightCount: count,
        red: rgba.filter((_, i) => i % 4 === 0),
        programs: renderer.info.programs?.length ?? -1,
        casterAlbedo: catcher.casterAlbedo,
        occluderIrradiance: catcher.occluderIrradiance,
      });
    };
    for (const count of args.skyLightCounts) draw(count);
    for (const albedo of args.casterAlbedoAfterwards ?? []) {
      catcher.casterAlbedo = albedo;
      draw(args.skyLightCounts[args.skyLightCounts.length - 1]!);
    }
    for (const irradiance of args.occluderIrradianceAfterwards ?? []) {
      catcher.occluderIrradiance = irradiance;
      draw(args.skyLightCounts[args.skyLightCounts.length - 1]!);
    }
    renderer.setRenderTarget(null);
    const gl = renderer.getContext();
    const result = {
      images,
      shaderErrors: errors,
      glErrors: glErrors(renderer),
      maxTextureUnits: gl.getParameter(gl.MAX_TEXTURE_IMAGE_UNITS) as number,
    };
    sphere.geometry.dispose();
    if (sphere instanceof InstancedMesh) sphere.dispose();
    sphereMaterial.dispose();
    catcher.dispose();
    background.dispose();
    video.dispose();
    target.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return result;
  },

  /**
   * The sun's penumbra: the sun overhead, a plate at height h covering x < 0, sky off, the catcher
   * (video 1.0, linear) seen from above into a float target, so each pixel is σ_s. Returns the
   * mean of each pixel column (x from −halfWidth to +halfWidth, world).
   */
  sunPenumbra(args: { height: number; halfWidth: number; size: number; sunShadowMapSizePx: number }) {
    const size = args.size;
    const renderer = createTestRenderer(size, size);
    const errors = captureShaderErrors(renderer);
    const target = createFloatTarget(size, size);
    const rig = new DaylightRig({ skyLightCount: 16, sunShadowMapSizePx: args.sunShadowMapSizePx });
    rig.setDaylight({ sunIrradiance: [1, 1, 1], skyIrradiance: [0, 0, 0], sunDirectionWorld: [0, 1, 0] });
    const white = new Float32Array([1, 1, 1, 1]);
    const video = new DataTexture(white, 1, 1, RGBAFormat, FloatType);
    video.colorSpace = LinearSRGBColorSpace;
    video.needsUpdate = true;
    const background = new VideoBackground(video);
    const catcher = new ShadowCatcher(rig, background, { size: 1 });
    const plateMaterial = new MeshLambertMaterial();
    const plate = new Mesh(new BoxGeometry(0.5, 0.01, 0.5), plateMaterial);
    plate.position.set(-0.25, args.height, 0);
    plate.castShadow = true;
    plate.layers.set(1); // casts (the rig ignores layers) but the camera, on layer 0, does not see it
    rig.shadowCasters = plate;
    const scene = new Scene();
    scene.add(rig, background, catcher, plate);
    const camera = topDownCamera(args.halfWidth);
    rig.update(renderer, Infinity);
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const rgba = readTargetFloats(renderer, target);
    const columns: number[] = [];
    for (let px = 0; px < size; px++) {
      let sum = 0;
      for (let py = 0; py < size; py++) sum += rgba[4 * (py * size + px)]!;
      columns.push(sum / size);
    }
    renderer.setRenderTarget(null);
    const result = { columns, shaderErrors: errors, glErrors: glErrors(renderer) };
    plate.geometry.dispose();
    plateMaterial.dispose();
    catcher.dispose();
    background.dispose();
    video.dispose();
    target.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return result;
  },

  /** renderer.info.memory before, while the rig draws (with N changed once), and after dispose. */
  disposeReturnsMemory() {
    const renderer = createTestRenderer(64, 64);
    const camera: Camera = new PerspectiveCamera(50, 1, 0.1, 20);
    camera.position.set(0, 1.5, 2);
    camera.lookAt(0, 0, 0);
    // three.js keeps one texture of its own for every renderer that has drawn a physical
    // material (the DFG look-up table): draw one first so the baseline includes it.
    const warmUp = new Mesh(new SphereGeometry(0.3, 8, 4), new MeshStandardMaterial());
    renderer.render(warmUp, camera);
    warmUp.geometry.dispose();
    warmUp.material.dispose();
    renderer.render(new Scene(), camera);
    const start = { ...renderer.info.memory };
    const rig = new DaylightRig({ skyLightCount: 16 });
    rig.setDaylight({
      sunIrradiance: [2, 2, 2],
      skyIrradiance: [0.5, 0.6, 0.8],
      sunDirectionWorld: [0.3, 0.8, -0.5],
    });
    const video = videoTexture(64, 64, [120, 130, 140]);
    const background = new VideoBackground(video);
    const catcher = new ShadowCatcher(rig, background);
    const material = new MeshStandardMaterial({ color: 0xcc8844, side: DoubleSide });
    augmentMaterial(material, rig);
    const model = new Mesh(new SphereGeometry(0.3, 16, 8), material);
    model.position.y = 0.3;
    model.castShadow = true;
    rig.shadowCasters = model;
    const scene = new Scene();
    scene.add(rig, background, catcher, model);
    for (let frame = 0; frame < 3; frame++) {
      if (frame === 1) rig.skyLightCount = 32;
      model.position.x = 0.1 * frame;
      rig.update(renderer, Infinity);
      renderer.render(scene, camera);
    }
    const during = { ...renderer.info.memory };
    model.geometry.dispose();
    material.dispose();
    catcher.dispose();
    background.dispose();
    video.dispose();
    rig.dispose();
    renderer.render(new Scene(), camera);
    const after = { ...renderer.info.memory };
    destroyTestRenderer(renderer);
    return { start, during, after };
  },

  /** Moving a caster marks every sky tile stale; each update re-renders `skyTilesPerUpdate` of them. */
  progressiveRebake(args: { skyLightCount: number; tilesPerUpdate: number }) {
    const renderer = createTestRenderer(32, 32);
    const rig = new DaylightRig({
      skyLightCount: args.skyLightCount,
      skyTilesPerUpdate: args.tilesPerUpdate,
    });
    const material = new MeshLambertMaterial();
    const model = new Mesh(new SphereGeometry(0.3, 8, 4), material);
    model.castShadow = true;
    rig.shadowCasters = model;
    const pending: number[] = [rig.pendingSkyShadowTiles];
    const versions: number[] = [rig.skyShadowVersion];
    const step = (maxTiles?: number): void => {
      rig.update(renderer, maxTiles);
      pending.push(rig.pendingSkyShadowTiles);
      versions.push(rig.skyShadowVersion);
    };
    for (let frame = 0; frame < 4; frame++) step();
    step(Infinity);
    step(); // nothing moved
    for (let frame = 0; frame < 4; frame++) {
      model.position.x = 0.1 * (frame + 1); // keeps moving: every update restarts the sweep
      step();
    }
    model.geometry.dispose();
    material.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return { pending, versions: versions.map((v) => v - versions[0]!) };
  },
};

export type ThreeScenarios = typeof scenarios;

try {
  publishScenarios(scenarios);
} catch (error) {
  reportPageError(error);
}
