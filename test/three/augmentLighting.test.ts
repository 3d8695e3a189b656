/**
 * Bounce light and the daylight environment in a real browser (Debian's Chromium, WebGL2 on
 * SwiftShader). Every expected value is a closed form on the scene's inputs:
 * - a white Lambertian sphere under the rig with the ground's bounce light renders, at normal n
 *   (tilt t from up), ρ/π·((n·ŝ)⁺E⊥sun + (1 + cos t)/2·E⊥sky + π·L_ground·(1 − cos t)/2): the
 *   sun, the uniform sky of a tilted plane and the view factor of an infinite plane from a tilted
 *   differential element (Howell's catalogue), ±2/255 encoded — with the environment map on as
 *   well (its diffuse must not be counted twice);
 * - with the options off the picture is the same bytes as without any ground radiance, and the
 *   ground term is absent (the formula without it, ±2/255);
 * - under the sphere, with the sun at the zenith, the ground is in the sphere's shadow within a
 *   disc of radius R; from the sphere's lowest point at height d the disc fills the view factor
 *   F = R²/(R² + d²) (parallel coaxial disc), so that point receives π·(F·L_shadow + (1 − F)·L_lit);
 *   16 cosine-weighted directions resolve F to within 1/32 (the tolerance added);
 * - the environment map's radiance is E⊥sky/π over the sky and the lit ground's below (read back
 *   through a samplerCube, to two half-float roundings), at every mip level whose GGX lobe stays
 *   away from the horizon;
 * - a white mirror (metalness 1, roughness 0) reflects the sky and the ground in the ratio of their
 *   radiances (pixels mirrored about the equator share n·v, so the BRDF cancels);
 * - after dispose(), renderer.info.memory is back where it started; the map is re-composed only
 *   when the estimate changes.
 */
import { describe, expect, it } from 'vitest';
import { linearToSrgb8, srgb8ToLinear } from '../browser/harness.js';
import { useScenarioPage } from '../browser/scenarioPage.js';
import type { LightingScenarios, SphereArgs } from '../browser/pages/lightingScenes.js';
import { cieRelativeLuminance } from '../../src/solar/cieStandardSky.js';

type Rgb = [number, number, number];

/** Runs scenario `name` in the page with `args` and returns its plain-data result. */
const run = useScenarioPage<LightingScenarios>('/test/browser/pages/lighting.html');

const unit = (v: Rgb): Rgb => {
  const n = Math.hypot(...v);
  return [v[0] / n, v[1] / n, v[2] / n];
};

const base: SphereArgs = {
  sunIrradiance: [1.2, 1.0, 0.8],
  skyIrradiance: [0.3, 0.35, 0.45],
  sunDirectionWorld: unit([0.5, 0.6, 0.4]),
  groundRadianceLit: [0.09, 0.085, 0.08],
  groundRadianceShadow: [0.015, 0.018, 0.024],
  groundBounce: true,
  environment: false,
  material: 'lambert',
  augmented: true,
  albedo: [0.8, 0.8, 0.8],
  radius: 0.5,
  centreHeight: 1,
  castShadow: false,
  view: 'side',
  size: 64,
  halfWidth: 0.55,
};

/** The sphere's normal at pixel (px, py) of the side view, or null off the sphere's inner part. */
function sideNormal(args: SphereArgs, px: number, py: number, minNz = 0.35): Rgb | null {
  const step = (2 * args.halfWidth) / args.size;
  const x = (-args.halfWidth + (px + 0.5) * step) / args.radius;
  const y = (-args.halfWidth + (py + 0.5) * step) / args.radius;
  const zz = 1 - x * x - y * y;
  if (zz < minNz * minNz) return null;
  return [x, y, Math.sqrt(zz)];
}

/** ρ/π·((n·ŝ)⁺E⊥sun + (1 + n_y)/2·E⊥sky + [π·(1 − n_y)/2·L_ground]) per channel, linear. */
function lambertExpected(args: SphereArgs, n: Rgb, withGround: boolean): Rgb {
  const s = args.sunDirectionWorld;
  const ns = Math.max(0, n[0] * s[0] + n[1] * s[1] + n[2] * s[2]);
  return [0, 1, 2].map((c) => {
    const ground = withGround ? Math.PI * 0.5 * (1 - n[1]) * args.groundRadianceLit[c]! : 0;
    return (
      (args.albedo[c]! / Math.PI) *
      (ns * args.sunIrradiance[c]! + 0.5 * (1 + n[1]) * args.skyIrradiance[c]! + ground)
    );
  }) as Rgb;
}

/** Worst |rendered − expected| in 8-bit codes over the sphere's inner pixels, and how many there were. */
function worstCodes(
  args: SphereArgs,
  pixels: number[],
  expected: (n: Rgb) => Rgb,
): { worst: number; count: number } {
  let worst = 0;
  let count = 0;
  for (let py = 0; py < args.size; py++) {
    for (let px = 0; px < args.size; px++) {
      const n = sideNormal(args, px, py);
      if (!n) continue;
      const want = expected(n);
      for (let c = 0; c < 3; c++)
        worst = Math.max(worst, Math.abs(pixels[4 * (py * args.size + px) + c]! - linearToSrgb8(want[c]!)));
      count++;
    }
  }
  return { worst, count };
}

describe('bounce light: the ground below lights the augmentation (rig option groundBounce)', () => {
  it('a white Lambertian sphere renders the sun, the sky and π·L·(1 − cos t)/2 of the ground, ±2/255', async () => {
    const result = await run('spheres', [base]);
    expect(result.shaderErrors).toEqual([]);
    const pixels = result.pixels[0]!;
    const { worst, count } = worstCodes(base, pixels, (n) => lambertExpected(base, n, true));
    expect(count).toBeGreaterThan(1500);
    expect(worst).toBeLessThanOrEqual(2);
    // The ground term is really there: without it the underside is far darker than rendered.
    const without = worstCodes(base, pixels, (n) => lambertExpected(base, n, false));
    expect(without.worst).toBeGreaterThan(20);
  });

  it('with the DaylightEnvironment on too: the same, its diffuse is not counted twice', async () => {
    const { pixels, shaderErrors } = await environmentRenders();
    expect(shaderErrors).toEqual([]);
    expect(
      worstCodes(ENVIRONMENT_CONFIGS[0]!, pixels[0]!, (n) => lambertExpected(base, n, true)).worst,
    ).toBeLessThanOrEqual(2);
  });

  it('off: the same bytes as a rig never given a ground radiance, and no ground term (±2/255)', async () => {
    const off = await run('spheres', [{ ...base, groundBounce: false }]);
    const none = await run('spheres', [
      {
        ...base,
        groundBounce: false,
        groundRadianceLit: [0, 0, 0],
        groundRadianceShadow: [0, 0, 0],
      },
    ]);
    expect(off.pixels[0]).toEqual(none.pixels[0]);
    expect(
      worstCodes(base, off.pixels[0]!, (n) => lambertExpected(base, n, false)).worst,
    ).toBeLessThanOrEqual(2);
  });

  for (const distanceRadii of [1, 2]) {
    it(`the sphere's own shadow darkens the ground it sees: lowest point ${distanceRadii} R above the ground`, async () => {
      const R = 0.5;
      const d = distanceRadii * R;
      const args: SphereArgs = {
        ...base,
        sunDirectionWorld: [0, 1, 0],
        castShadow: true,
        view: 'below',
        radius: R,
        centreHeight: R + d,
        size: 64,
        halfWidth: 0.55,
      };
      const rendered = await run('spheres', [args]);
      expect(rendered.shaderErrors).toEqual([]);
      const result = { pixels: rendered.pixels[0]! };
      const F = (R * R) / (R * R + d * d); // view factor of the shadow disc from the lowest point
      // Mean over the 4×4 pixels at the centre (normals within 3° of straight down).
      const k = 2;
      const acc: Rgb = [0, 0, 0];
      for (let py = args.size / 2 - k; py < args.size / 2 + k; py++)
        for (let px = args.size / 2 - k; px < args.size / 2 + k; px++)
          for (let c = 0; c < 3; c++)
            acc[c] = acc[c]! + srgb8ToLinear(result.pixels[4 * (py * args.size + px) + c]!) / (4 * k * k);
      for (let c = 0; c < 3; c++) {
        const lit = args.groundRadianceLit[c]!;
        const shadow = args.groundRadianceShadow[c]!;
        const want = args.albedo[c]! * (F * shadow + (1 - F) * lit); // ρ/π · π·(F·L' + (1 − F)·L)
        // 16 directions resolve F to 1/32; then the encoding's ±2 codes.
        const tolerance = (args.albedo[c]! * (lit - shadow)) / 32;
        expect(linearToSrgb8(acc[c]!)).toBeGreaterThanOrEqual(linearToSrgb8(want - tolerance) - 2);
        expect(linearToSrgb8(acc[c]!)).toBeLessThanOrEqual(linearToSrgb8(want + tolerance) + 2);
      }
    });
  }
});

/**
 * The renders that need the environment, in one page call (one rig, one environment, so three.js
 * prefilters its basis once: 8 s on SwiftShader): the white Lambertian sphere with bounce light,
 * then a white mirror sphere not augmented and augmented (no sun, so that only the environment
 * shows on it).
 */
const MIRROR: SphereArgs = {
  ...base,
  sunIrradiance: [0, 0, 0],
  environment: true,
  material: 'mirror',
  albedo: [1, 1, 1],
};
const ENVIRONMENT_CONFIGS: readonly SphereArgs[] = [
  { ...base, environment: true },
  { ...MIRROR, augmented: false },
  { ...MIRROR, augmented: true },
];
let environmentPromise: ReturnType<typeof run<'spheres'>> | null = null;
function environmentRenders(): ReturnType<typeof run<'spheres'>> {
  environmentPromise ??= run('spheres', [...ENVIRONMENT_CONFIGS]);
  return environmentPromise;
}

describe('DaylightEnvironment: the estimate as scene.environment (specular)', () => {
  const skyIrradiance: Rgb = [0.3, 0.35, 0.45];
  const groundRadianceLit: Rgb = [0.09, 0.085, 0.08];

  it('holds E⊥sky/π over the sky and the lit ground below (mip levels off the horizon), re-composes only on a change, frees everything', async () => {
    const directions: Rgb[] = [
      [0, 1, 0],
      [0, -1, 0],
      unit([0.5, 0.5, 0.2]),
      unit([-0.3, -0.6, 0.5]),
      [0, 1, 0],
      [0, -1, 0],
      [0, 1, 0],
      [0, -1, 0],
    ];
    const lods = [0, 0, 0, 0, 2, 2, 4, 4];
    const result = await run('environment', { skyIrradiance, groundRadianceLit, directions, lods });
    expect(result.shaderErrors).toEqual([]);
    expect(result.levels).toBeGreaterThan(4);
    // Its life: composed for the first estimate and for the 3 % change only; memory back after dispose().
    expect(result.drew).toEqual([true, false, true, false]);
    expect(result.composeCount).toBe(2);
    expect(result.during.textures).toBeGreaterThan(result.before.textures);
    expect(result.after).toEqual(result.before);
    for (let i = 0; i < directions.length; i++) {
      const want = directions[i]![1] > 0 ? skyIrradiance.map((e) => e / Math.PI) : groundRadianceLit;
      // Two half-float roundings (the prefiltered basis, then the composed map), 2⁻¹⁰ relative each.
      for (let c = 0; c < 3; c++)
        expect(
          Math.abs(result.floats[4 * i + c]! / want[c]! - 1),
          `direction ${i}, channel ${c}`,
        ).toBeLessThan(2 * 2 ** -10);
    }
  });

  it('a white mirror reflects sky and ground in the ratio of their radiances', async () => {
    const rendered = await environmentRenders();
    for (const k of [1, 2]) {
      const args = ENVIRONMENT_CONFIGS[k]!;
      const result = { pixels: rendered.pixels[k]! };
      // Pixel pairs mirrored about the equator (py ↔ size − 1 − py) with the reflected ray at
      // least 0.3 above or below the horizon (r_y = 2 n_z n_y for a view along −z).
      let pairs = 0;
      for (let py = args.size / 2; py < args.size; py++) {
        for (let px = 0; px < args.size; px++) {
          const n = sideNormal(args, px, py, 0.3);
          if (!n || 2 * n[2] * n[1] < 0.3) continue;
          const up = result.pixels.slice(4 * (py * args.size + px), 4 * (py * args.size + px) + 3);
          const downRow = args.size - 1 - py;
          const down = result.pixels.slice(
            4 * (downRow * args.size + px),
            4 * (downRow * args.size + px) + 3,
          );
          for (let c = 0; c < 3; c++) {
            const ratio = skyIrradiance[c]! / Math.PI / groundRadianceLit[c]!;
            // The ground-facing pixel, scaled by the ratio, is the sky-facing one (±2 codes).
            expect(Math.abs(linearToSrgb8(srgb8ToLinear(down[c]!) * ratio) - up[c]!)).toBeLessThanOrEqual(2);
          }
          pairs++;
        }
      }
      expect(pairs).toBeGreaterThan(200);
    }
  });
});

describe('sky radiance distribution: the CIE standard clear sky (rig option skyModel)', () => {
  /**
   * E(n)/E⊥sky for the CIE sky: ∫ L(ω)(n·ω)⁺ dω / ∫ L(ω) ω_y dω over the upper hemisphere,
   * by a 400 × 800 midpoint quadrature in (zenith, azimuth) of the published formula
   * (src/solar/cieStandardSky.ts, checked against colour-science in test/solar).
   */
  function cieIrradianceShare(n: Rgb, sun: Rgb): number {
    let num = 0;
    let den = 0;
    const nz = 400;
    const na = 800;
    for (let i = 0; i < nz; i++) {
      const z = ((i + 0.5) / nz) * (Math.PI / 2);
      const sz = Math.sin(z);
      for (let j = 0; j < na; j++) {
        const a = ((j + 0.5) / na) * 2 * Math.PI;
        const w: Rgb = [sz * Math.cos(a), Math.cos(z), sz * Math.sin(a)];
        const l = cieRelativeLuminance(12, w, sun) * sz; // × sin z: the solid angle element
        num += l * Math.max(0, n[0] * w[0] + n[1] * w[1] + n[2] * w[2]);
        den += l * w[1];
      }
    }
    return num / den;
  }

  it('a white Lambertian sphere under the CIE clear sky alone renders its irradiance integral (256 lights, ±1 % + 1/255)', async () => {
    const sun = unit([0.6, 0.64, 0.3]);
    const args: SphereArgs = {
      ...base,
      sunIrradiance: [0, 0, 0],
      sunDirectionWorld: sun,
      groundBounce: false,
      skyModel: 'cie-clear',
      skyLightCount: 256,
      size: 32,
    };
    const cie = await run('spheres', [args]);
    const uniform = await run('spheres', [{ ...args, skyModel: 'uniform' }]);
    expect(cie.shaderErrors).toEqual([]);
    let worstCie = 0;
    let worstUniform = 0;
    let count = 0;
    for (let py = 0; py < args.size; py += 3)
      for (let px = 0; px < args.size; px += 3) {
        const n = sideNormal(args, px, py);
        if (!n) continue;
        const share = cieIrradianceShare(n, sun);
        for (let c = 0; c < 3; c++) {
          const want = (args.albedo[c]! / Math.PI) * share * args.skyIrradiance[c]!;
          const got = cie.pixels[0]![4 * (py * args.size + px) + c]!;
          const lo = linearToSrgb8(want * 0.99) - 1;
          const hi = linearToSrgb8(want * 1.01) + 1;
          worstCie = Math.max(worstCie, got < lo ? lo - got : got > hi ? got - hi : 0);
          worstUniform = Math.max(
            worstUniform,
            Math.abs(uniform.pixels[0]![4 * (py * args.size + px) + c]! - linearToSrgb8(want)),
          );
        }
        count++;
      }
    expect(count).toBeGreaterThan(40);
    expect(worstCie).toBe(0);
    // The option matters: the uniform sky misses the CIE irradiance by far more than that.
    expect(worstUniform).toBeGreaterThan(8);
  });

  it("'uniform' is the default: the same bytes as a rig made without the option", async () => {
    const withOption = await run('spheres', [{ ...base, skyModel: 'uniform' }]);
    const without = await run('spheres', [{ ...base, skyModel: undefined }]);
    expect(withOption.pixels[0]).toEqual(without.pixels[0]);
  });
});
