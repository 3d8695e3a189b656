/**
 * E_occ = π·Σ F_i·L_i at a ground point (src/estimate/occluderIrradiance.ts) against closed forms
 * that do not come from lumbra:
 * - F of one finite wall: Howell, Mengüç, Daun & Siegel, "A Catalog of Radiation Heat Transfer
 *   Configuration Factors" (www.thermalradiation.net), a plane element to a perpendicular
 *   rectangle with one edge in the element's plane, F = 1/(2π)·[atan(1/Y) − Y/√(X²+Y²)·atan(1/√(X²+Y²))],
 *   X = h/b, Y = d/b (as test/geometry/occluderFormFactors.test.ts);
 * - L of a vertical Lambertian face (n_y = 0) of albedo ρ: ρ/π·(max(0, n·ŝ)·E⊥sun + ½·E⊥sky) +
 *   ρ·½·L_ground, the sky and the ground each filling half its hemisphere, L_ground the lit
 *   patch's radiance for a sunlit face and the mean of the two patches' for a shaded one
 *   (the model occluderBounce.ts documents), written out here per channel;
 * - E = π·F·L from a uniform Lambertian emitter (Cohen & Wallace 1993, Sec. 2.5).
 */
import { describe, expect, it } from 'vitest';
import type { OccluderPolygon } from '../../src/geometry/planeSkyVisibility.js';
import { DEFAULT_SURFACE_ALBEDO, type SurfaceLight } from '../../src/estimate/occluderBounce.js';
import { OccluderIrradianceAt, occluderIrradiance } from '../../src/estimate/occluderIrradiance.js';
import { occluderFormFactors } from '../../src/geometry/occluderFormFactors.js';
import type { Vec3 } from '../../src/math/vec3.js';

function perpendicularCorner(b: number, h: number, d: number): number {
  const X = h / b;
  const Y = d / b;
  const r = Math.sqrt(X * X + Y * Y);
  return (Math.atan(1 / Y) - (Y / r) * Math.atan(1 / r)) / (2 * Math.PI);
}

const [B, H, D] = [1.5, 2.5, 0.85];
/** A wall in the plane z = D from x = 0 to B, up to H: its face toward the origin has normal −z. */
const WALL: OccluderPolygon = {
  id: 'wall',
  pointsWorld: [
    [0, 0, D],
    [B, 0, D],
    [B, H, D],
    [0, H, D],
  ],
};
const unit = (v: Vec3): Vec3 => {
  const l = Math.hypot(...v);
  return [v[0] / l, v[1] / l, v[2] / l];
};
const light = (sunDirectionWorld: Vec3): SurfaceLight => ({
  sunIrradiance: [2.1, 1.9, 1.6],
  skyIrradiance: [0.55, 0.62, 0.8],
  sunDirectionWorld,
  groundRadianceLit: [0.21, 0.2, 0.18],
  groundRadianceShadow: [0.05, 0.055, 0.07],
});

/** π·F·L for the wall's −z face, channel c, from the formulas in the header. */
function expectedWall(l: SurfaceLight, albedo: number, c: number): number {
  const F = perpendicularCorner(B, H, D);
  const ns = -l.sunDirectionWorld[2]; // n = (0, 0, −1)
  const ground =
    ns > 0 ? l.groundRadianceLit[c]! : (l.groundRadianceLit[c]! + l.groundRadianceShadow[c]!) / 2;
  const L =
    (albedo / Math.PI) * (Math.max(0, ns) * l.sunIrradiance[c]! + 0.5 * l.skyIrradiance[c]!) +
    albedo * 0.5 * ground;
  return Math.PI * F * L;
}

describe('occluderIrradiance', () => {
  const sunlitFace = light(unit([0.3, 0.6, -0.74])); // the sun behind the point: the face toward it is lit
  const shadedFace = light(unit([-0.2, 0.5, 0.84])); // the sun behind the wall

  it('one wall, its face sunlit or shaded: π·F·L of the closed forms, per channel', () => {
    const seen = occluderFormFactors([0, 0, 0], [0, 1, 0], [WALL]).occluders;
    for (const l of [sunlitFace, shadedFace])
      for (const albedo of [DEFAULT_SURFACE_ALBEDO, 0.8]) {
        const e = occluderIrradiance(seen, l, albedo);
        for (let c = 0; c < 3; c++) expect(e[c]).toBeCloseTo(expectedWall(l, albedo, c), 12);
      }
    // The default albedo is DEFAULT_SURFACE_ALBEDO (0.35, concrete).
    expect(occluderIrradiance(seen, sunlitFace)[1]).toBeCloseTo(expectedWall(sunlitFace, 0.35, 1), 12);
  });

  it('a measured face replaces the modelled one: π·F·L_measured', () => {
    const seen = occluderFormFactors([0, 0, 0], [0, 1, 0], [WALL]).occluders;
    const measured: Vec3 = [0.3, 0.25, 0.2];
    const e = occluderIrradiance(seen, sunlitFace, 0.35, [0, 0, 0], (i) => (i === 0 ? measured : null));
    const F = perpendicularCorner(B, H, D);
    for (let c = 0; c < 3; c++) expect(e[c]).toBeCloseTo(Math.PI * F * measured[c]!, 12);
  });

  it('no planes: exactly 0; an albedo outside [0, 1]: a RangeError', () => {
    expect(occluderIrradiance([], sunlitFace)).toEqual([0, 0, 0]);
    expect(() => occluderIrradiance([], sunlitFace, 1.2)).toThrow(RangeError);
    expect(() => occluderIrradiance([], sunlitFace, Number.NaN)).toThrow(RangeError);
  });

  it('OccluderIrradianceAt: the same value, form factors kept until the point or the planes change', () => {
    const at = new OccluderIrradianceAt();
    expect(at.irradiance(sunlitFace)).toEqual([0, 0, 0]); // no point, no planes
    const planes = [WALL];
    at.setPolygons(planes);
    at.setPoint([0, 0, 0]);
    const e = at.irradiance(sunlitFace);
    for (let c = 0; c < 3; c++) expect(e[c]).toBeCloseTo(expectedWall(sunlitFace, 0.35, c), 12);
    const first = at.formFactors;
    expect(at.blocked).toBeCloseTo(perpendicularCorner(B, H, D), 12);
    at.setPoint([0.0002, 0, 0.0003]); // under OCCLUDER_POINT_CHANGE_M: kept
    at.setPolygons(planes);
    expect(at.formFactors).toBe(first);
    // Moved 0.35 m away from the wall: the wall is now at 1.2 m, F from the same formula.
    at.setPoint([0, 0, -0.35]);
    expect(at.formFactors).not.toBe(first);
    expect(at.formFactors[0]!.formFactor).toBeCloseTo(perpendicularCorner(B, H, D + 0.35), 12);
    // A new planes array without the wall: nothing.
    at.setPolygons([]);
    expect(at.irradiance(sunlitFace)).toEqual([0, 0, 0]);
    expect(at.blocked).toBe(0);
  });
});
