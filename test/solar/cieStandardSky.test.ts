import { describe, expect, it } from 'vitest';
import { cieRelativeLuminance, cieSkyLightWeights } from '../../src/solar/cieStandardSky.js';
import { skyLightDirections } from '../../src/three/skyLightDirections.js';

/** Unit vector, y up, from zenith angle and azimuth (degrees; azimuth from +x toward +z). */
function dir(zenithDeg: number, azimuthDeg: number): [number, number, number] {
  const z = (zenithDeg * Math.PI) / 180;
  const a = (azimuthDeg * Math.PI) / 180;
  return [Math.sin(z) * Math.cos(a), Math.cos(z), Math.sin(z) * Math.sin(a)];
}

describe('CIE standard general sky (CIE S 011/E:2003)', () => {
  it('matches colour-science’s published example for type 12', () => {
    // colour.phenomena.sky_luminance_distribution_CIE2003(12, radians(45), radians(180),
    // radians(30), radians(0)) = 0.4544524… (colour-science documentation, "Examples"): the
    // element at Z = 45°, the sun at Z_s = 30° on the opposite azimuth.
    expect(cieRelativeLuminance(12, dir(45, 180), dir(30, 0))).toBeCloseTo(0.4544524, 6);
  });

  it('is 1 at the zenith and symmetric about the sun’s vertical (both clear types)', () => {
    for (const type of [12, 13] as const) {
      expect(cieRelativeLuminance(type, [0, 1, 0], dir(50, 30))).toBeCloseTo(1, 12);
      expect(cieRelativeLuminance(type, dir(60, 30 + 70), dir(50, 30))).toBeCloseTo(
        cieRelativeLuminance(type, dir(60, 30 - 70), dir(50, 30)),
        12,
      );
    }
  });

  it('hand-worked type 13 value: element at Z = 60° on the sun’s azimuth, sun at Z_s = 40°', () => {
    // χ = 20° = 0.349066 rad. φ(60°) = 1 − exp(−0.32/0.5) = 0.472708; φ(0) = 1 − exp(−0.32) =
    // 0.273851. f(χ) = 1 + 16(exp(−1.047198) − exp(−4.712389)) + 0.3 cos² 20° = 1 + 16(0.350920
    // − 0.008983) + 0.3·0.883022 = 6.735891; f(Z_s = 40° = 0.698132) = 1 + 16(exp(−2.094395) −
    // 0.008983) + 0.3 cos² 40° = 1 + 16(0.123144 − 0.008983) + 0.3·0.586824 = 3.002630.
    // L/L_z = 6.735891·0.472708 / (3.002630·0.273851) = 3.184126 / 0.822273 = 3.87232.
    expect(cieRelativeLuminance(13, dir(60, 10), dir(40, 10))).toBeCloseTo(3.8723, 3);
  });

  it('weights keep the level ground’s irradiance and brighten the sky round the sun', () => {
    const n = 64;
    const directions = skyLightDirections(n);
    const sun = dir(40, 0);
    const w = cieSkyLightWeights(12, directions, n, sun, new Float32Array(n));
    let weighted = 0;
    let plain = 0;
    let brightest = 0;
    for (let i = 0; i < n; i++) {
      const y = directions[3 * i + 1]!;
      weighted += w[i]! * y;
      plain += y;
      if (w[i]! > w[brightest]!) brightest = i;
    }
    expect(weighted).toBeCloseTo(plain, 4);
    // The clear sky's circumsolar peak: its brightest light lies near the sun.
    const b = 3 * brightest;
    const cosChi = directions[b]! * sun[0] + directions[b + 1]! * sun[1] + directions[b + 2]! * sun[2];
    expect(cosChi).toBeGreaterThan(Math.cos((30 * Math.PI) / 180));
  });

  it('rejects a sky type that is not one of the clear ones', () => {
    expect(() => cieRelativeLuminance(7 as 12, [0, 1, 0], [0, 1, 0])).toThrow(RangeError);
  });
});

describe("DaylightRig's skyModel option (construction and weights, no GL)", () => {
  it('rejects an unknown model with a RangeError', async () => {
    const { DaylightRig } = await import('../../src/three/daylightRig.js');
    expect(() => new DaylightRig({ skyModel: 'perez' as never })).toThrow(RangeError);
  });

  it("puts the CIE weights of the current sun in the frames texture's w, 1 for 'uniform'", async () => {
    const { DaylightRig } = await import('../../src/three/daylightRig.js');
    const sun = dir(35, 120);
    const n = 32;
    const weightsOf = (rig: InstanceType<typeof DaylightRig>): number[] => {
      const data = (rig.uniforms.lumbraSkyFrames.value!.image as { data: Float32Array }).data;
      return Array.from({ length: n }, (_, i) => data[4 * (n + i) + 3]!);
    };
    const cie = new DaylightRig({ skyLightCount: n, skyModel: 'cie-clear' });
    cie.setSunDirectionWorld(sun[0], sun[1], sun[2]);
    const want = cieSkyLightWeights(12, skyLightDirections(n), n, sun, new Float32Array(n));
    weightsOf(cie).forEach((w, i) => expect(w).toBeCloseTo(want[i]!, 5));
    const uniform = new DaylightRig({ skyLightCount: n });
    uniform.setSunDirectionWorld(sun[0], sun[1], sun[2]);
    expect(weightsOf(uniform)).toEqual(new Array(n).fill(1));
    cie.dispose();
    uniform.dispose();
  });
});
