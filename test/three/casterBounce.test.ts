/**
 * The ShadowCatcher's casterAlbedo option in a real browser (Debian's Chromium, WebGL2 on
 * SwiftShader): the light a virtual object reflects onto the ground where it hides the sky.
 *
 * Scene (threeScenes.ts skyOcclusion): a sphere of radius R resting on a level catcher, sky only
 * (E⊥sky = π, no sun), the video a uniform linear value v, rendered from above into a float
 * target, so each catcher pixel is v × the Eq. 15 ratio (plus the bounce with the option).
 *
 * Expected, from outside lumbra's shader: a Lambertian sphere of albedo ρ under a uniform sky of
 * E⊥sky and above a ground of radiance v has, at normal n, the radiance
 * ρ/π·(E⊥sky·(1 + n_y)/2 + π·v·(1 − n_y)/2) (the tilted element's view of the sky hemisphere and
 * of the ground plane, Howell's catalogue); the ground point p receives ∫ L cos θ_p dω over the
 * part of the sphere it sees — here by a 300 × 600 midpoint quadrature over the sphere's surface
 * (dω = cos θ_q dA / d²). The option promises that irradiance with the sphere's share of p's
 * hemisphere, F, taken from the catcher's own sky lights (F_lights = 1 − ratio without the
 * option, measured in the same run) instead of the exact F = (R/D)³, i.e. exact × F_lights/F.
 * With it off the catcher is the plain Eq. 15 one: the same floats as a catcher without the
 * option, and albedo 0 adds nothing. Set after construction (`catcher.casterAlbedo = ρ`, after the
 * catcher has been drawn without it) it renders the same floats as given at construction, a
 * change of albedo makes no new program, and null takes the term out again.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { useScenarioPage } from '../browser/scenarioPage.js';
import { Texture } from 'three';
import { DaylightRig, ShadowCatcher, VideoBackground } from '../../src/three/index.js';
import type { ThreeScenarios } from '../browser/pages/threeScenes.js';

/** Runs scenario `name` in the page with `args` and returns its plain-data result. */
const run = useScenarioPage<ThreeScenarios>('/test/browser/pages/three.html');

const R = 0.5;
const HALF_WIDTH = 2;
const SIZE = 64;
const V = 0.25; // the video, linear
const ALBEDO = 0.8;
const SKY = Math.PI;

/** ∫ L cos θ_p dω from the sphere (centre (0, R, 0)) at ground point (x, 0, z), exactly (quadrature). */
function sphereIrradiance(x: number, z: number): { irradiance: number; coverage: number } {
  const nt = 300;
  const np = 600;
  let irradiance = 0;
  let coverage = 0; // ∫ cos θ_p dω / π: the sphere's share of the hemisphere
  for (let i = 0; i < nt; i++) {
    const theta = ((i + 0.5) / nt) * Math.PI;
    const st = Math.sin(theta);
    const ny = Math.cos(theta);
    for (let j = 0; j < np; j++) {
      const phi = ((j + 0.5) / np) * 2 * Math.PI;
      const nx = st * Math.cos(phi);
      const nz = st * Math.sin(phi);
      const wx = R * nx - x;
      const wy = R + R * ny;
      const wz = R * nz - z;
      const d2 = wx * wx + wy * wy + wz * wz;
      const d = Math.sqrt(d2);
      const cosQ = -(nx * wx + ny * wy + nz * wz) / d;
      const cosP = wy / d;
      if (cosQ <= 0 || cosP <= 0) continue;
      const dOmega = (cosQ * R * R * st * (Math.PI / nt) * ((2 * Math.PI) / np)) / d2;
      const radiance = (ALBEDO / Math.PI) * (SKY * 0.5 * (1 + ny) + Math.PI * V * 0.5 * (1 - ny));
      irradiance += radiance * cosP * dOmega;
      coverage += (cosP * dOmega) / Math.PI;
    }
  }
  return { irradiance, coverage };
}

type SkyOcclusion = ReturnType<ThreeScenarios['skyOcclusion']>;
const COMMON = { skyLightCounts: [128], radius: R, halfWidth: HALF_WIDTH, size: SIZE, video: V };
const RGB: [number, number, number] = [ALBEDO, 0.3, 0.1]; // red as ALBEDO: the red floats as ALBEDO's

describe('ShadowCatcher casterAlbedo: the augmentation lights the ground it shades', () => {
  // Two catchers, each drawn several times: made without the option (images: plain; then set to
  // ALBEDO, 0, RGB, null), and made with ALBEDO (images: lit; then set to 0, null).
  let later: SkyOcclusion;
  let atStart: SkyOcclusion;
  beforeAll(async () => {
    later = await run('skyOcclusion', { ...COMMON, casterAlbedoAfterwards: [ALBEDO, 0, RGB, null] });
    atStart = await run('skyOcclusion', {
      ...COMMON,
      casterAlbedo: ALBEDO,
      casterAlbedoAfterwards: [0, null],
    });
  }, 180_000);

  it('adds the light a Lambertian sphere reflects, within 2 % of the exact integral (F from the sky lights)', () => {
    const plain = { images: [later.images[0]!] };
    const lit = { images: [atStart.images[0]!] };
    expect(atStart.shaderErrors).toEqual([]);
    expect(atStart.glErrors).toEqual([]);
    let worst = 0;
    let count = 0;
    for (let py = 0; py < SIZE; py += 2) {
      for (let px = 0; px < SIZE; px += 2) {
        const x = -HALF_WIDTH + ((px + 0.5) * 2 * HALF_WIDTH) / SIZE;
        const z = HALF_WIDTH - ((py + 0.5) * 2 * HALF_WIDTH) / SIZE;
        const D = Math.hypot(x, R, z); // from the sphere's centre
        if (D < 1.3 * R || D > 3 * R) continue;
        const i = py * SIZE + px;
        const ratioPlain = plain.images[0]!.red[i]! / V;
        const fLights = 1 - ratioPlain;
        const { irradiance, coverage } = sphereIrradiance(x, z);
        const want = (irradiance / SKY) * (fLights / coverage); // the ratio's added part
        const got = (lit.images[0]!.red[i]! - plain.images[0]!.red[i]!) / V;
        worst = Math.max(worst, Math.abs(got - want) / want);
        count++;
      }
    }
    expect(count).toBeGreaterThan(100);
    expect(worst).toBeLessThan(0.02); // measured 0.3 %
  });

  it('set after construction renders the same floats as given at construction; 0 and null as none', () => {
    expect(later.shaderErrors).toEqual([]);
    expect(later.glErrors).toEqual([]);
    const [plain, setLit, setZero, setRgb, setOff] = later.images;
    const [lit, litZero, litOff] = atStart.images;
    expect(plain!.casterAlbedo).toBeNull();
    // The term is really in: the sphere's light raises the shadow.
    expect(lit!.red.some((x, i) => x > plain!.red[i]! + 1e-3)).toBe(true);
    expect(setLit!.red).toEqual(lit!.red);
    expect(setLit!.casterAlbedo?.map((c) => Number(c.toFixed(6)))).toEqual([ALBEDO, ALBEDO, ALBEDO]);
    expect(setRgb!.red).toEqual(lit!.red);
    // Albedo 0 (the term still in) and null (the term out) are the plain catcher, float for float.
    for (const image of [setZero, setOff, litZero, litOff]) expect(image!.red).toEqual(plain!.red);
    expect(setOff!.casterAlbedo).toBeNull();
    expect(litOff!.casterAlbedo).toBeNull();
    // A change of albedo is a uniform: no program is added.
    expect(setZero!.programs).toBe(setLit!.programs);
    expect(setRgb!.programs).toBe(setLit!.programs);
  });

  it('rejects an albedo that is not a number or three in [0, 1]', async () => {
    // Construction only (no GL needed): the real rig and background.
    const rig = new DaylightRig();
    const texture = new Texture();
    const background = new VideoBackground(texture);
    for (const bad of [1.5, -0.1, Number.NaN, [0.5, 0.5]])
      expect(() => new ShadowCatcher(rig, background, { casterAlbedo: bad })).toThrow(RangeError);
    const catcher = new ShadowCatcher(rig, background, { casterAlbedo: [0.6, 0.12, 0.06] });
    expect(catcher.casterAlbedo?.map((c) => Number(c.toFixed(6)))).toEqual([0.6, 0.12, 0.06]);
    const plain = new ShadowCatcher(rig, background);
    expect(plain.casterAlbedo).toBeNull();
    // The setter checks like the option and leaves the catcher as it was when it throws.
    for (const bad of [1.5, -0.1, Number.NaN, [0.5, 0.5], [0.5, 0.5, 2], 'red' as unknown as number]) {
      expect(() => (plain.casterAlbedo = bad)).toThrow(RangeError);
      expect(() => (catcher.casterAlbedo = bad)).toThrow(RangeError);
    }
    expect(plain.casterAlbedo).toBeNull();
    expect(plain.material.defines.LUMBRA_CASTER_BOUNCE).toBeUndefined();
    expect(catcher.casterAlbedo?.map((c) => Number(c.toFixed(6)))).toEqual([0.6, 0.12, 0.06]);
    // On: the define and one program change; a new albedo is the uniform alone.
    const version = plain.material.version;
    plain.casterAlbedo = new Float32Array([0.25, 0.5, 1]);
    expect(plain.casterAlbedo).toEqual([0.25, 0.5, 1]);
    expect(plain.material.defines.LUMBRA_CASTER_BOUNCE).toBe('');
    expect(plain.material.version).toBe(version + 1);
    plain.casterAlbedo = 0.4;
    expect(plain.casterAlbedo?.map((c) => Number(c.toFixed(6)))).toEqual([0.4, 0.4, 0.4]);
    expect(plain.material.version).toBe(version + 1);
    plain.casterAlbedo = null;
    expect(plain.casterAlbedo).toBeNull();
    expect(plain.material.defines.LUMBRA_CASTER_BOUNCE).toBeUndefined();
    expect(plain.material.version).toBe(version + 2);
    plain.dispose();
    catcher.dispose();
    background.dispose();
    texture.dispose();
    rig.dispose();
  });
});
