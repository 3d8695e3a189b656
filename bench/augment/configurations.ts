/**
 * The rows of the augmentation benchmark's table: each a configuration — the options handed to
 * lumbra's public API (estimateDaylight's input, every pair's input, the DaylightRig's and the
 * ShadowCatcher's options), or one of the baselines' renderers. A new lumbra feature becomes a
 * row by naming its options here; nothing else in the harness changes.
 *
 * An option's value may depend on the scene (a SceneFacts → value function): the ground's known
 * albedo, say, which is the relative luminance (Eq. 11) of the ground texture's mean linear
 * albedo, from the scene generator — what a person who knows the ground would give.
 */
import { GROUND_MATERIALS, type GroundMaterial } from '../../src/estimate/groundAlbedo.js';
import type { PageRender } from './augmentPage.js';

/** What a row's options may read of a scene (the generator's, not lumbra's). */
export interface SceneFacts {
  /** The generator's ground material: asphalt, grass, paving, light-stone. */
  groundMaterial: string;
  /** Its mean albedo's relative luminance (Eq. 11). */
  groundAlbedo: number;
  /** The scene's scene name (e.g. wall-paving-z40). */
  scene: string;
}

/**
 * The relative luminance (Eq. 11) of the generator's albedo for the boxes of a scene
 * (bench/scenes/lumbra_scenes/layouts.py): the walls are PLASTER (0.55, 0.50, 0.44), the
 * canopies GREY_CONCRETE (0.42, 0.41, 0.39) — what a person who knows the wall would give.
 */
export function surfaceAlbedoKnown(scene: SceneFacts): number {
  const [r, g, b] = scene.scene.startsWith('wall-') ? [0.55, 0.5, 0.44] : [0.42, 0.41, 0.39];
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/** An option's value, or a function of the scene giving it. */
export type OptionValue = number | string | boolean | ((scene: SceneFacts) => number | string | boolean);

/** The scene's known ground albedo. */
export const groundAlbedoKnown = (scene: SceneFacts): number => scene.groundAlbedo;

/**
 * What a person picks from the app's Ground list (GROUND_MATERIALS) for the generator's ground:
 * the same name where the list has it; light stone (ρ ≈ 0.55) is not on the list, and concrete
 * (0.35) is the nearest kind of ground that is.
 */
export const PICKED_MATERIAL: Readonly<Record<string, GroundMaterial>> = {
  asphalt: 'asphalt',
  grass: 'grass',
  paving: 'paving',
  'light-stone': 'concrete',
};

/** The ground classes' albedos, darkest first, each once (the reference cards left out). */
const CLASS_ALBEDOS = [
  ...new Set(
    Object.values(GROUND_MATERIALS)
      .filter((m) => !m.reference)
      .map((m) => m.albedo),
  ),
].sort((a, b) => a - b);

function pickedAlbedo(scene: SceneFacts): number {
  const name = PICKED_MATERIAL[scene.groundMaterial];
  if (!name) throw new RangeError(`no Ground-list material for the scene's ${scene.groundMaterial}`);
  return GROUND_MATERIALS[name].albedo;
}

/**
 * The albedo of the class `step` places from the pick in CLASS_ALBEDOS (−1 darker, +1 brighter):
 * a person wrong by one class. Past either end of the list, the pick's own literature range
 * bound (min or max) stands in.
 */
export function albedoOneClassOff(step: -1 | 1): (scene: SceneFacts) => number {
  return (scene) => {
    const picked = pickedAlbedo(scene);
    const i = CLASS_ALBEDOS.indexOf(picked) + step;
    if (i >= 0 && i < CLASS_ALBEDOS.length) return CLASS_ALBEDOS[i]!;
    const range = GROUND_MATERIALS[PICKED_MATERIAL[scene.groundMaterial]!];
    return step < 0 ? range.min : range.max;
  };
}

export interface AugmentConfiguration {
  id: string;
  label: string;
  /** Merged into estimateDaylight's input (EstimateInput). */
  estimate?: Record<string, OptionValue>;
  /** Merged into every pair the patches give (PairInput). */
  pairs?: Record<string, OptionValue>;
  /** 'estimate' (default): lumbra's estimate from the frame; 'truth': the renderer's own light (reads the answer). */
  light?: 'estimate' | 'truth';
  /** What draws the object: lumbra/three with options, the typical three.js set-up, or nothing (the frame as is). */
  render: PageRender | { kind: 'none' };
  /** A reference row (reads the answer or draws nothing): set apart in the table. */
  reference?: boolean;
  /**
   * The light of the recording's planes (src/estimate/occluderBounce.ts): taken off the patches
   * before the solve (`estimate`), added to the catcher's irradiance (`catcher`, its
   * `occluderIrradiance` at the object's foot); faces measured from the frame where it shows them
   * (`measure`), else modelled with `albedo` (default DEFAULT_SURFACE_ALBEDO).
   */
  surfaces?: {
    estimate: boolean;
    catcher: boolean;
    measure: boolean;
    albedo?: number | ((scene: SceneFacts) => number);
  };
}

export const CONFIGURATIONS: readonly AugmentConfiguration[] = [
  {
    id: 'frame-as-is',
    label: 'no virtual object (the object-free frame as is)',
    render: { kind: 'none' },
    reference: true,
  },
  {
    id: 'three-typical',
    label: 'typical three.js: DirectionalLight (SPA sun) + HemisphereLight, defaults; ShadowMaterial 0.8',
    render: { kind: 'three-typical' },
  },
  {
    id: 'paper',
    label: "the paper's configuration: sun + 16 sky lights, V = 1, Eq. 10 scale (ρ̄ = 0.25), no bounce",
    pairs: { skyVisibilityLit: 1, skyVisibilityShadow: 1 },
    render: { kind: 'lumbra', rig: { skyLightCount: 16 } },
  },
  {
    id: 'lumbra',
    label: 'lumbra today (defaults: 64 sky lights, V from the recording, Eq. 10 scale)',
    render: { kind: 'lumbra' },
  },
  {
    id: 'lumbra-caster',
    label: "lumbra today + the catcher's `casterAlbedo` (the object's reflected light on the ground)",
    render: { kind: 'lumbra', casterBounce: true },
  },
  {
    id: 'lumbra-mean-albedo-ground',
    label: "lumbra today, Eq. 10's ρ̄ = the ground's albedo (meanAlbedo)",
    estimate: { meanAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra' },
  },
  {
    id: 'ground-albedo',
    label: "lumbra + `groundAlbedo` = the ground's albedo (known exactly)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra' },
  },
  {
    id: 'ground-picked',
    label: 'lumbra + `groundAlbedo` of the material picked from the Ground list',
    estimate: { groundAlbedo: pickedAlbedo },
    render: { kind: 'lumbra' },
  },
  {
    id: 'ground-picked-darker',
    label: 'lumbra + `groundAlbedo` one class darker than the pick',
    estimate: { groundAlbedo: albedoOneClassOff(-1) },
    render: { kind: 'lumbra' },
  },
  {
    id: 'ground-picked-brighter',
    label: 'lumbra + `groundAlbedo` one class brighter than the pick',
    estimate: { groundAlbedo: albedoOneClassOff(1) },
    render: { kind: 'lumbra' },
  },
  {
    id: 'ground-albedo-bounce',
    label: 'lumbra + `groundAlbedo` known + `groundBounce`',
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true } },
  },
  {
    id: 'ground-albedo-bounce-environment',
    label: 'lumbra + `groundAlbedo` known + `groundBounce` + `DaylightEnvironment`',
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {} },
  },
  {
    id: 'ground-albedo-bounce-environment-caster',
    label:
      "lumbra + `groundAlbedo` known + `groundBounce` + `DaylightEnvironment` + the catcher's `casterAlbedo` (the object's light on the ground)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {}, casterBounce: true },
  },
  {
    id: 'ground-albedo-bounce-environment-caster-surfaces',
    label:
      "lumbra + `groundAlbedo` known + `groundBounce` + `DaylightEnvironment` + `casterAlbedo` + the planes' light (`occluderRadiance` off the patches, the catcher's `occluderIrradiance` and `skyVisibilityBefore` at the object; faces measured in the frame where shown, else modelled with albedo 0.35)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {}, casterBounce: true },
    surfaces: { estimate: true, catcher: true, measure: true },
  },
  {
    id: 'ground-albedo-bounce-environment-caster-surfaces-known',
    label: "… the same, the planes' albedo known (the generator's wall and canopy albedo)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {}, casterBounce: true },
    surfaces: { estimate: true, catcher: true, measure: true, albedo: surfaceAlbedoKnown },
  },
  {
    id: 'ground-albedo-bounce-environment-caster-surfaces-estimate',
    label: "… the planes' light (albedo 0.35) in the estimate only (no catcher term)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {}, casterBounce: true },
    surfaces: { estimate: true, catcher: false, measure: true },
  },
  {
    id: 'ground-albedo-bounce-environment-caster-surfaces-catcher',
    label: "… the planes' light (albedo 0.35) in the catcher only (the estimate without it)",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {}, casterBounce: true },
    surfaces: { estimate: false, catcher: true, measure: true },
  },
  {
    id: 'lumbra-caster-cie',
    label: "lumbra today + `casterAlbedo` + the rig's `skyModel: 'cie-clear'` (CIE clear sky, type 12)",
    render: { kind: 'lumbra', rig: { skyModel: 'cie-clear' }, casterBounce: true },
  },
  {
    id: 'ground-albedo-bounce-environment-caster-cie',
    label:
      "lumbra + `groundAlbedo` known + `groundBounce` + `DaylightEnvironment` + `casterAlbedo` + `skyModel: 'cie-clear'`",
    estimate: { groundAlbedo: groundAlbedoKnown },
    render: {
      kind: 'lumbra',
      rig: { groundBounce: true, skyModel: 'cie-clear' },
      environment: {},
      casterBounce: true,
    },
  },
  {
    id: 'truth-light',
    label: "lumbra/three today lit with the renderer's true E⊥sun, E⊥sky (reads the answer)",
    light: 'truth',
    render: { kind: 'lumbra' },
    reference: true,
  },
  {
    id: 'truth-light-bounce-environment',
    label: 'the same + `groundBounce` + `DaylightEnvironment` (reads the answer)',
    light: 'truth',
    render: { kind: 'lumbra', rig: { groundBounce: true }, environment: {} },
    reference: true,
  },
];

/** The options with every per-scene value resolved. */
export function resolveOptions(
  options: Record<string, OptionValue> | undefined,
  scene: SceneFacts,
): Record<string, number | string | boolean> {
  const out: Record<string, number | string | boolean> = {};
  for (const [key, value] of Object.entries(options ?? {}))
    out[key] = typeof value === 'function' ? value(scene) : value;
  return out;
}
