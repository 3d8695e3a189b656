/**
 * lumbra/three in a real browser: Debian's Chromium, WebGL2 on SwiftShader, no mocks. Every
 * expected value is the paper's formula (or a closed-form view factor) on the scene's inputs:
 * - a level white Lambertian plane under the rig renders ρ/π·((n·ŝ)·E⊥sun + E⊥sky) per channel
 *   (Eq. 14 with W), ±1/255 encoded;
 * - the shadow catcher with nothing on it is the identity on the video, ±1/255;
 * - in a full sun shadow with sky visibility 1 the catcher gives video × β per channel, with
 *   β = E⊥sky / ((n·ŝ)E⊥sun + E⊥sky) (Eq. 7 over Eq. 6 with V = V' = 1), ±1/255 encoded;
 * - N = 64 and N = 128 link and render, and the sky-only image of a sphere (radius R) on a
 *   plane converges as N grows to the analytic sky visibility. On the plane at distance d from
 *   the contact point the sphere fills a cone of half-angle α (sin α = R/D, D² = d² + R²) whose
 *   axis is γ from the zenith (cos γ = R/D), just wholly above the horizon (α + γ = 90°); a cone
 *   above the horizon has projected solid angle π sin²α cos γ (Nusselt's analogue), so the view
 *   factor is F = (R/D)² cos γ = R³/(d² + R²)^{3/2} and the visibility 1 − F (Howell, A Catalog
 *   of Radiation Heat Transfer Configuration Factors, "differential planar element to sphere").
 *   On the sphere, at θ from the top, it is (1 + cos θ)/2 (a tilted plane under a uniform sky),
 *   which the rig now renders exactly for every N (the unoccluded sky it shares with the estimator);
 * - the sun's shadow behind a straight edge has the penumbra of the sun's 0.53° disc (the lit
 *   fraction of a uniform disc cut by a straight edge, closed form in the test);
 * - after dispose(), renderer.info.memory is back where it started;
 * - a moved caster re-bakes the sky atlas a few tiles per update.
 */
import { describe, expect, it } from 'vitest';
import { linearToSrgb8, srgb8ToLinear } from '../browser/harness.js';
import { useScenarioPage } from '../browser/scenarioPage.js';
import { skyLightDirections } from '../../src/three/skyLightDirections.js';
import type { ThreeScenarios } from '../browser/pages/threeScenes.js';

type Rgb = [number, number, number];

/** Runs scenario `name` in the page with `args` and returns its plain-data result. */
const run = useScenarioPage<ThreeScenarios>('/test/browser/pages/three.html');

function unit(v: Rgb): Rgb {
  const n = Math.hypot(...v);
  return [v[0] / n, v[1] / n, v[2] / n];
}

describe('DaylightRig on a level white Lambertian plane (Eq. 14)', () => {
  const sun: Rgb = [1.2, 1.0, 0.8];
  const sky: Rgb = [0.3, 0.35, 0.45];
  const albedo: Rgb = [0.8, 0.7, 0.6];
  const cases: {
    label: string;
    sunDirectionWorld: Rgb;
    skyLightCount: number;
    material: 'lambert' | 'standard';
    sunOn: boolean;
  }[] = [
    {
      label: 'N = 16, sun 36° from zenith',
      sunDirectionWorld: [0.3, 0.8, -0.5],
      skyLightCount: 16,
      material: 'lambert',
      sunOn: true,
    },
    {
      label: 'N = 1',
      sunDirectionWorld: [0.3, 0.8, -0.5],
      skyLightCount: 1,
      material: 'lambert',
      sunOn: true,
    },
    {
      label: 'N = 128, low sun',
      sunDirectionWorld: [0.9, 0.2, 0.1],
      skyLightCount: 128,
      material: 'lambert',
      sunOn: true,
    },
    {
      label: 'sun below the horizon: sky only',
      sunDirectionWorld: [0.9, -0.2, 0.1],
      skyLightCount: 32,
      material: 'lambert',
      sunOn: true,
    },
    {
      label: 'MeshStandardMaterial, sky only: no specular from the sky',
      sunDirectionWorld: [0.3, 0.8, -0.5],
      skyLightCount: 64,
      material: 'standard',
      sunOn: false,
    },
  ];
  for (const c of cases) {
    it(`renders ρ/π·((n·ŝ)E⊥sun + E⊥sky) ±1/255 encoded: ${c.label}`, async () => {
      const sunIrradiance: Rgb = c.sunOn ? sun : [0, 0, 0];
      const result = await run('planeUnderRig', {
        sunIrradiance,
        skyIrradiance: sky,
        sunDirectionWorld: c.sunDirectionWorld,
        skyLightCount: c.skyLightCount,
        albedo,
        material: c.material,
      });
      expect(result.shaderErrors).toEqual([]);
      expect(result.glErrors).toEqual([]);
      const cosSun = Math.max(0, unit(c.sunDirectionWorld)[1]); // n = up
      for (let ch = 0; ch < 3; ch++) {
        const expected = (albedo[ch]! / Math.PI) * (cosSun * sunIrradiance[ch]! + sky[ch]!); // Eq. 14
        expect(Math.abs(result.centre[ch]! - linearToSrgb8(expected))).toBeLessThanOrEqual(1);
      }
    }, 60_000);
  }
});

describe('ShadowCatcher (Eq. 15)', () => {
  it.each([
    ['an sRGB-marked texture', false],
    ['a raw texture after switching the background to decode in the shader (WebXR camera images)', true],
  ])(
    'is the identity on the video, ±1/255, with nothing on it (perspective view): %s',
    async (_, switchToRawVideo) => {
      const r = await run('catcherIdentity', {
        sunIrradiance: [1.5, 1.3, 1.0],
        skyIrradiance: [0.3, 0.35, 0.45],
        sunDirectionWorld: [0.3, 0.8, -0.5],
        skyLightCount: 16,
        switchToRawVideo,
      });
      expect(r.shaderErrors).toEqual([]);
      expect(r.glErrors).toEqual([]);
      let worst = 0;
      let covered = 0;
      let worstCovered = 0;
      for (let p = 0; p < r.width * r.height; p++) {
        const onCatcher = r.catcherOnly[4 * p]! + r.catcherOnly[4 * p + 1]! + r.catcherOnly[4 * p + 2]! > 0;
        if (onCatcher) covered++;
        for (let c = 0; c < 3; c++) {
          worst = Math.max(worst, Math.abs(r.pixels[4 * p + c]! - r.video[4 * p + c]!));
          if (onCatcher)
            worstCovered = Math.max(worstCovered, Math.abs(r.catcherOnly[4 * p + c]! - r.video[4 * p + c]!));
        }
      }
      expect(covered / (r.width * r.height)).toBeGreaterThan(0.3); // the catcher really is on screen
      expect(worst).toBeLessThanOrEqual(1);
      expect(worstCovered).toBeLessThanOrEqual(1);
    },
    60_000,
  );

  it('gives video × β per channel under a full sun shadow with sky visibility 1, ±1/255 encoded', async () => {
    const skyLightCount = 16;
    const lights = skyLightDirections(skyLightCount);
    // The sun direction farthest from every sky light, so that a small occluder along ŝ hides the
    // sun from the origin and no sky light: the origin's sky visibility is exactly 1.
    let best: Rgb = [0, 1, 0];
    let bestAngle = 0;
    for (let zenithDeg = 20; zenithDeg <= 55; zenithDeg += 1) {
      for (let azimuthDeg = 0; azimuthDeg < 360; azimuthDeg += 2) {
        const z = (zenithDeg * Math.PI) / 180;
        const a = (azimuthDeg * Math.PI) / 180;
        const s: Rgb = [Math.sin(z) * Math.sin(a), Math.cos(z), -Math.sin(z) * Math.cos(a)];
        let minAngle = Math.PI;
        for (let i = 0; i < skyLightCount; i++)
          minAngle = Math.min(
            minAngle,
            Math.acos(
              Math.min(1, s[0] * lights[3 * i]! + s[1] * lights[3 * i + 1]! + s[2] * lights[3 * i + 2]!),
            ),
          );
        if (minAngle > bestAngle) [best, bestAngle] = [s, minAngle];
      }
    }
    const occluderRadius = 0.2;
    const occluderDistance = 4;
    expect(bestAngle).toBeGreaterThan(2 * Math.asin(occluderRadius / occluderDistance)); // margin for the test's premise
    const sunIrradiance: Rgb = [2.0, 1.6, 1.1];
    const skyIrradiance: Rgb = [0.35, 0.42, 0.6];
    const video8: Rgb = [200, 150, 90];
    const r = await run('catcherUnderSunShadow', {
      sunIrradiance,
      skyIrradiance,
      sunDirectionWorld: best,
      skyLightCount,
      video8,
      occluderRadius,
      occluderDistance,
    });
    expect(r.shaderErrors).toEqual([]);
    expect(r.glErrors).toEqual([]);
    for (let c = 0; c < 3; c++) {
      const beta = skyIrradiance[c]! / (best[1] * sunIrradiance[c]! + skyIrradiance[c]!); // Eq. 6, 7: P'/P
      expect(Math.abs(r.centre[c]! - linearToSrgb8(srgb8ToLinear(video8[c]!) * beta))).toBeLessThanOrEqual(1);
    }
  }, 60_000);
});

describe("the sun's soft shadow", () => {
  it('has the penumbra of a 0.53° disc behind a straight edge: 10–90 % width ±20 %, half-lit at the edge ±0.1', async () => {
    const height = 1.5;
    const halfWidth = 0.02;
    const size = 200;
    const r = await run('sunPenumbra', { height, halfWidth, size, sunShadowMapSizePx: 2048 });
    expect(r.shaderErrors).toEqual([]);
    expect(r.glErrors).toEqual([]);
    // A uniform disc of angular radius α seen past an edge at height h: the lit fraction at
    // offset x is the disc's segment beyond c = −x/(h tan α): (acos c − c√(1 − c²))/π.
    const rho = height * Math.tan((0.265 * Math.PI) / 180);
    const litFraction = (x: number): number => {
      const c = Math.min(1, Math.max(-1, -x / rho));
      return (Math.acos(c) - c * Math.sqrt(1 - c * c)) / Math.PI;
    };
    const xs = r.columns.map((_, px) => -halfWidth + ((px + 0.5) * 2 * halfWidth) / size);
    const crossing = (values: number[], level: number): number => {
      for (let i = 1; i < values.length; i++) {
        if (values[i - 1]! < level && values[i]! >= level)
          return (
            xs[i - 1]! + ((level - values[i - 1]!) / (values[i]! - values[i - 1]!)) * (xs[i]! - xs[i - 1]!)
          );
      }
      return Number.NaN;
    };
    const analytic = xs.map(litFraction);
    const expectedWidth = crossing(analytic, 0.9) - crossing(analytic, 0.1);
    const measuredWidth = crossing(r.columns, 0.9) - crossing(r.columns, 0.1);
    expect(measuredWidth / expectedWidth).toBeGreaterThan(0.8);
    expect(measuredWidth / expectedWidth).toBeLessThan(1.2);
    const atEdge = r.columns[Math.round(size / 2)]!;
    expect(Math.abs(atEdge - 0.5)).toBeLessThan(0.1);
    expect(r.columns[0]!).toBeLessThan(0.02); // umbra
    expect(r.columns[size - 1]!).toBeGreaterThan(0.98); // full sun
  }, 60_000);
});

describe('sky shadows past the texture-unit limit', () => {
  const modes = [
    {
      mode: 'catcher with its baked sky-visibility map (default), atlas tiles drawn in one batch',
      skyVisibilityMapSizePx: undefined,
      instanced: false,
    },
    { mode: 'catcher looping over the N lights per pixel', skyVisibilityMapSizePx: 0, instanced: false },
    {
      mode: 'an InstancedMesh caster: atlas drawn a pass per tile',
      skyVisibilityMapSizePx: undefined,
      instanced: true,
    },
  ] as const;
  for (const { mode, skyVisibilityMapSizePx, instanced } of modes) {
    it(`links and renders N = 16, 64, 128 and converges to the analytic sky visibility of a sphere on a plane: ${mode}`, async () => {
      const radius = 0.5;
      const halfWidth = 2;
      const size = 96;
      const r = await run('skyOcclusion', {
        skyLightCounts: [16, 64, 128],
        radius,
        halfWidth,
        size,
        instanced,
        ...(skyVisibilityMapSizePx === undefined ? {} : { skyVisibilityMapSizePx }),
      });
      expect(r.shaderErrors).toEqual([]);
      expect(r.glErrors).toEqual([]);
      const errors = r.images.map((image) => {
        let plane = 0;
        let planeCount = 0;
        let sphere = 0;
        let sphereCount = 0;
        for (let py = 0; py < size; py++) {
          for (let px = 0; px < size; px++) {
            const x = -halfWidth + ((px + 0.5) * 2 * halfWidth) / size;
            const z = halfWidth - ((py + 0.5) * 2 * halfWidth) / size;
            const d2 = x * x + z * z;
            const value = image.red[py * size + px]!;
            if (d2 > (1.1 * radius) ** 2) {
              plane += Math.abs(value - (1 - radius ** 3 / (d2 + radius ** 2) ** 1.5)); // 1 − view factor to the sphere
              planeCount++;
            } else if (d2 < (0.9 * radius) ** 2) {
              sphere += Math.abs(value - (1 + Math.sqrt(1 - d2 / radius ** 2)) / 2); // (1 + cos θ)/2
              sphereCount++;
            }
          }
        }
        return {
          n: image.skyLightCount,
          plane: plane / planeCount,
          sphere: sphere / sphereCount,
          programs: image.programs,
        };
      });
      const [e16, e64, e128] = errors as [(typeof errors)[0], (typeof errors)[0], (typeof errors)[0]];
      // Mean absolute error of the sky visibility (a fraction, 0–1).
      expect(e16.plane).toBeLessThan(0.03);
      expect(e64.plane).toBeLessThan(0.01);
      expect(e128.plane).toBeLessThan(0.006);
      // On the sphere nothing but the ground hides the sky, and the rig scales the lights' share to
      // the exact unoccluded sky of the tilt, (1 + cos θ)/2 (src/geometry/unoccludedSkyVisibility.ts):
      // exact for every N, to the 8-bit read-back (half a code ≈ 0.002) and the rim's pixels.
      expect(e16.sphere).toBeLessThan(0.004);
      expect(e64.sphere).toBeLessThan(0.004);
      expect(e128.sphere).toBeLessThan(0.004);
      expect(e64.plane).toBeLessThan(e16.plane);
      expect(e128.plane).toBeLessThan(e64.plane);
      // N changes at run time without new shader programs, and uses 3 texture units for any N.
      expect(new Set(errors.map((e) => e.programs)).size).toBe(1);
      expect(r.maxTextureUnits).toBeGreaterThanOrEqual(16);
    }, 120_000);
  }

  it('re-bakes the sky atlas progressively when a caster moves, and not when nothing does', async () => {
    const r = await run('progressiveRebake', { skyLightCount: 40, tilesPerUpdate: 16 });
    // Before the first update; 4 updates of 16 tiles (the last has none left); all at once; a still
    // frame; then 4 updates with the caster moving each time.
    expect(r.pending).toEqual([0, 24, 8, 0, 0, 0, 0, 24, 24, 24, 24]);
    // The version that catchers' baked maps follow: bumped when a sweep completes, and once per N
    // tiles redrawn while the caster keeps moving (16 + 16 + 16 ≥ 40 at the third move).
    expect(r.versions).toEqual([0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2]);
  }, 60_000);
});

describe('resources', () => {
  it('returns renderer.info.memory to its start after dispose()', async () => {
    const r = await run('disposeReturnsMemory');
    expect(r.during.textures).toBeGreaterThan(r.start.textures);
    expect(r.during.geometries).toBeGreaterThan(r.start.geometries);
    expect(r.after).toEqual(r.start);
  }, 60_000);
});
