/**
 * Scenes for test/three/augmentLighting.test.ts (real WebGL2 on SwiftShader): a sphere seen from
 * the side by an orthographic camera on +z looking toward −z (screen up = world y), so pixel
 * (px, py) (rows bottom to top) sees world x = −h + (px + ½)·2h/S, y = cy − h + (py + ½)·2h/S.
 * Each scenario renders, reads back, frees everything and returns plain numbers; the test
 * computes the expected values (analytic, in Node).
 */
import {
  Color,
  LinearSRGBColorSpace,
  Mesh,
  MeshLambertMaterial,
  MeshStandardMaterial,
  OrthographicCamera,
  PlaneGeometry,
  Scene,
  ShaderMaterial,
  SphereGeometry,
  Vector3,
  type Material,
  type WebGLRenderer,
} from 'three';
import {
  augmentMaterial,
  DaylightEnvironment,
  DaylightRig,
  type SkyModel,
} from '../../../src/three/index.js';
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

export interface SphereArgs {
  sunIrradiance: Rgb;
  skyIrradiance: Rgb;
  sunDirectionWorld: Rgb;
  groundRadianceLit: Rgb;
  groundRadianceShadow: Rgb;
  /** Rig option groundBounce. */
  groundBounce: boolean;
  /** A DaylightEnvironment as scene.environment. */
  environment: boolean;
  material: 'lambert' | 'mirror';
  /** Whether the material is augmented (lit by the rig). */
  augmented: boolean;
  albedo: Rgb;
  radius: number;
  /** Height of the sphere's centre above the ground (y = 0). */
  centreHeight: number;
  castShadow: boolean;
  /** 'side': from +z, horizontal; 'below': from under the ground, looking up (screen up = −z). */
  view: 'side' | 'below';
  size: number;
  halfWidth: number;
  /** Rig option skyModel (default 'uniform') and N (default 64). */
  skyModel?: SkyModel;
  skyLightCount?: number;
}

function sideCamera(halfWidth: number, centreY: number): OrthographicCamera {
  const camera = new OrthographicCamera(-halfWidth, halfWidth, halfWidth, -halfWidth, 0.1, 100);
  camera.position.set(0, centreY, 20);
  camera.lookAt(0, centreY, 0);
  camera.updateMatrixWorld();
  return camera;
}

function belowCamera(halfWidth: number): OrthographicCamera {
  const camera = new OrthographicCamera(-halfWidth, halfWidth, halfWidth, -halfWidth, 0.1, 100);
  camera.position.set(0, -20, 0);
  camera.up.set(0, 0, -1);
  camera.lookAt(0, 0, 0);
  camera.updateMatrixWorld();
  return camera;
}

function shaderErrors(renderer: WebGLRenderer): string[] {
  const errors: string[] = [];
  renderer.debug.checkShaderErrors = true;
  renderer.debug.onShaderError = (gl, program, vs, fs) => {
    errors.push(
      [gl.getProgramInfoLog(program), gl.getShaderInfoLog(vs), gl.getShaderInfoLog(fs)]
        .filter(Boolean)
        .join('\n'),
    );
  };
  return errors;
}

const scenarios = {
  /**
   * Spheres under one rig (and one environment, prefiltered once for all of them), one after
   * another: each one's canvas pixels, sRGB 8-bit. Every config must share the size and the
   * rig option groundBounce; the daylight is set per config.
   */
  spheres(list: SphereArgs[]) {
    const first = list[0]!;
    if (list.some((a) => a.size !== first.size || a.groundBounce !== first.groundBounce))
      throw new Error('spheres(): every config needs the same size and groundBounce');
    const renderer = createTestRenderer(first.size, first.size);
    const errors = shaderErrors(renderer);
    const rig = new DaylightRig({
      skyLightCount: first.skyLightCount ?? 64,
      groundBounce: first.groundBounce,
      skyModel: first.skyModel ?? 'uniform',
    });
    const environment = list.some((a) => a.environment) ? new DaylightEnvironment(rig) : null;
    const pixels: number[][] = [];
    for (const args of list) {
      rig.setDaylight(args);
      const color = new Color().setRGB(...args.albedo, LinearSRGBColorSpace);
      const material: Material =
        args.material === 'lambert'
          ? new MeshLambertMaterial({ color })
          : new MeshStandardMaterial({ color, roughness: 0, metalness: 1 });
      if (args.augmented) augmentMaterial(material, rig);
      const sphere = new Mesh(new SphereGeometry(args.radius, 96, 48), material);
      sphere.position.set(0, args.centreHeight, 0);
      sphere.castShadow = args.castShadow;
      rig.shadowCasters = sphere;
      const scene = new Scene();
      scene.add(rig, sphere);
      const camera =
        args.view === 'side' ? sideCamera(args.halfWidth, args.centreHeight) : belowCamera(args.halfWidth);
      rig.update(renderer, Infinity);
      if (environment && args.environment) {
        environment.update(renderer);
        scene.environment = environment.texture;
      }
      renderer.render(scene, camera);
      pixels.push(readCanvasRgba8(renderer));
      scene.remove(rig);
      sphere.geometry.dispose();
      material.dispose();
    }
    environment?.dispose();
    rig.dispose();
    destroyTestRenderer(renderer);
    return { pixels, shaderErrors: errors };
  },

  /**
   * The environment map itself and its life, with one prefilter: renderer.info.memory before;
   * the map's radiance in given world directions at given mip levels, read through a samplerCube
   * into a float target (one pixel per direction, linear); then updates with the same estimate,
   * a 3 % brighter sky and a 0.03 % change (below the threshold); memory then and after dispose().
   */
  environment(args: { skyIrradiance: Rgb; groundRadianceLit: Rgb; directions: Rgb[]; lods: number[] }) {
    const count = args.directions.length;
    const renderer = createTestRenderer(count, 1);
    const errors = shaderErrors(renderer);
    const before = { ...renderer.info.memory };
    const rig = new DaylightRig({ skyLightCount: 16, groundBounce: true });
    const daylight = {
      sunIrradiance: [1, 1, 1],
      skyIrradiance: [...args.skyIrradiance],
      sunDirectionWorld: [0, 1, 0],
    };
    rig.setDaylight(daylight);
    rig.setGroundRadiance(args.groundRadianceLit, [0, 0, 0]);
    const environment = new DaylightEnvironment(rig);
    const drew = [environment.update(renderer), environment.update(renderer)];
    const material = new ShaderMaterial({
      uniforms: {
        map: { value: environment.texture },
        directions: { value: args.directions.map((d) => new Vector3(...d)) },
        lods: { value: args.lods },
      },
      vertexShader: 'void main() { gl_Position = vec4( position.xy, 0.0, 1.0 ); }',
      fragmentShader: `
        uniform samplerCube map;
        uniform vec3 directions[${count}];
        uniform float lods[${count}];
        void main() {
          int i = int( gl_FragCoord.x );
          gl_FragColor = vec4( textureLod( map, directions[ i ], lods[ i ] ).rgb, 1.0 );
        }`,
    });
    const quad = new Mesh(new PlaneGeometry(2, 2), material);
    quad.frustumCulled = false;
    const target = createFloatTarget(count, 1);
    renderer.setRenderTarget(target);
    renderer.render(quad, new OrthographicCamera());
    renderer.setRenderTarget(null);
    const floats = readTargetFloats(renderer, target);
    const levels = environment.texture!.mipmaps.length;
    target.dispose();
    quad.geometry.dispose();
    material.dispose();
    daylight.skyIrradiance[0] = 1.033 * args.skyIrradiance[0];
    rig.setDaylight(daylight);
    drew.push(environment.update(renderer));
    daylight.skyIrradiance[0] = 1.0003 * daylight.skyIrradiance[0]!;
    rig.setDaylight(daylight);
    drew.push(environment.update(renderer));
    const during = { ...renderer.info.memory };
    const composeCount = environment.composeCount;
    environment.dispose();
    rig.dispose();
    const after = { ...renderer.info.memory };
    destroyTestRenderer(renderer);
    return { floats, levels, before, during, after, drew, composeCount, shaderErrors: errors };
  },
};

export type LightingScenarios = typeof scenarios;

try {
  publishScenarios(scenarios);
} catch (error) {
  reportPageError(error);
}
