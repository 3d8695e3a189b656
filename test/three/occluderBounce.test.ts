/**
 * The ShadowCatcher's occluderIrradiance option in a real browser (Debian's Chromium, WebGL2 on
 * SwiftShader): the light known real surfaces (a sunlit wall) reflect onto the ground, which
 * reaches a virtual shadow as it reaches the ground around it.
 *
 * Scene (threeScenes.ts skyOcclusion): a sphere resting on a level catcher, sky only
 * (E⊥sky = π, no sun), the video a uniform linear value v, rendered from above into a float
 * target, so each catcher pixel is v × the Eq. 15 ratio r₀ = after/before (before = π).
 * Expected (docs/rendering.md and the option's definition: E_occ in both irradiances): with the
 * option each pixel is v·(r₀·π + E_occ)/(π + E_occ), r₀ measured without it in the same run;
 * the shadow gets lighter, open ground stays the video. Off (never set, null, or 0) the catcher is
 * the plain one, float for float; set after construction it renders what the option renders, a
 * new value is one uniform (no new program).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { Texture } from 'three';
import { useScenarioPage } from '../browser/scenarioPage.js';
import { DaylightRig, ShadowCatcher, VideoBackground } from '../../src/three/index.js';
import type { ThreeScenarios } from '../browser/pages/threeScenes.js';

const run = useScenarioPage<ThreeScenarios>('/test/browser/pages/three.html');

const SIZE = 48;
const V = 0.25;
const SKY = Math.PI;
const E_OCC: [number, number, number] = [0.8, 0.2, 0.1]; // red: 0.8 (about a quarter of the sky's)
type SkyOcclusion = ReturnType<ThreeScenarios['skyOcclusion']>;
const COMMON = { skyLightCounts: [64], radius: 0.5, halfWidth: 2, size: SIZE, video: V };

describe('ShadowCatcher occluderIrradiance: the real surfaces light the virtual shadow too', () => {
  let later: SkyOcclusion;
  let atStart: SkyOcclusion;
  beforeAll(async () => {
    // Made without the option: plain; then set E_OCC, 0, null.
    later = await run('skyOcclusion', { ...COMMON, occluderIrradianceAfterwards: [E_OCC, [0, 0, 0], null] });
    // Made with it: lit; then null.
    atStart = await run('skyOcclusion', {
      ...COMMON,
      occluderIrradiance: E_OCC,
      occluderIrradianceAfterwards: [null],
    });
  }, 180_000);

  it('adds E_occ to the irradiance before and after: v·(r₀·π + E_occ)/(π + E_occ)', () => {
    expect(atStart.shaderErrors).toEqual([]);
    expect(atStart.glErrors).toEqual([]);
    const plain = later.images[0]!.red;
    const lit = atStart.images[0]!.red;
    let shaded = 0;
    let worst = 0;
    let darkestPlain = Number.POSITIVE_INFINITY;
    let darkestIndex = -1;
    for (let i = 0; i < plain.length; i++) {
      // Catcher pixels only: not those the sphere (radius 0.5 at the centre, seen from above) covers.
      const x = -COMMON.halfWidth + (((i % SIZE) + 0.5) * 2 * COMMON.halfWidth) / SIZE;
      const z = COMMON.halfWidth - ((Math.floor(i / SIZE) + 0.5) * 2 * COMMON.halfWidth) / SIZE;
      if (Math.hypot(x, z) < 1.2 * COMMON.radius) continue;
      const r0 = plain[i]! / V;
      const want = (V * (r0 * SKY + E_OCC[0])) / (SKY + E_OCC[0]);
      worst = Math.max(worst, Math.abs(lit[i]! - want));
      if (r0 < 0.9) shaded++;
      if (plain[i]! < darkestPlain) {
        darkestPlain = plain[i]!;
        darkestIndex = i;
      }
    }
    expect(shaded).toBeGreaterThan(20); // the sphere's sky shadow is in the picture
    expect(worst).toBeLessThan(1e-5); // float32 arithmetic (measured: 1.3e-8)
    // The shadow is lighter with the wall's light in it; open ground is the video still.
    expect(darkestPlain).toBeLessThan(0.9 * V);
    expect(lit[darkestIndex]!).toBeGreaterThan(plain[darkestIndex]! + 0.01);
  });

  it('set later renders the same floats as the option; 0 and null are the plain catcher', () => {
    expect(later.shaderErrors).toEqual([]);
    const [plain, setLit, setZero, setOff] = later.images;
    const [lit, litOff] = atStart.images;
    expect(plain!.occluderIrradiance).toBeNull();
    expect(setLit!.red).toEqual(lit!.red);
    expect(setLit!.occluderIrradiance?.map((c) => Number(c.toFixed(6)))).toEqual(E_OCC);
    for (const image of [setZero, setOff, litOff]) expect(image!.red).toEqual(plain!.red);
    expect(setOff!.occluderIrradiance).toBeNull();
    expect(setZero!.programs).toBe(setLit!.programs);
  });

  it('rejects a value that is not three finite numbers ≥ 0, and leaves the catcher as it was', () => {
    const rig = new DaylightRig();
    const texture = new Texture();
    const background = new VideoBackground(texture);
    const bad = [
      [1, 1],
      [1, -1, 0],
      [Number.NaN, 0, 0],
      [Number.POSITIVE_INFINITY, 0, 0],
      2 as unknown as number[],
    ];
    for (const value of bad)
      expect(() => new ShadowCatcher(rig, background, { occluderIrradiance: value })).toThrow(RangeError);
    const catcher = new ShadowCatcher(rig, background, { occluderIrradiance: [0.5, 0.25, 0.125] });
    expect(catcher.occluderIrradiance).toEqual([0.5, 0.25, 0.125]);
    expect(catcher.material.defines.LUMBRA_OCCLUDER_BOUNCE).toBe('');
    for (const value of bad) expect(() => (catcher.occluderIrradiance = value)).toThrow(RangeError);
    expect(catcher.occluderIrradiance).toEqual([0.5, 0.25, 0.125]);
    const version = catcher.material.version;
    catcher.occluderIrradiance = [1, 1, 1];
    expect(catcher.material.version).toBe(version); // a uniform alone
    catcher.occluderIrradiance = null;
    expect(catcher.material.defines.LUMBRA_OCCLUDER_BOUNCE).toBeUndefined();
    expect(catcher.material.version).toBe(version + 1);
    catcher.dispose();
    background.dispose();
    texture.dispose();
    rig.dispose();
  });
});
