/**
 * What the augmentation benchmark's shadow error is made of (issue 11): per scene and object, the
 * shadow region's mean ΔE00 (score.ts's region and metric) of composites that each take one part
 * of the shadow from the truth and the rest from lumbra, so the parts' shares can be read off.
 *
 * The ground's light in a camera's units is A + B per channel: A = sun·E_sun, B = sky·E_sky from
 * the object-free renders (render_truth.py). With the object, the truth is σ_t·A + S_t·B, where
 * σ_t = sun_obj/sun_free and S_t = sky_obj/sky_free per pixel and channel (Mitsuba's, path depth
 * 8: the object's shadow and the light it bounces onto the ground). The geometric parts without
 * any bounce: σ_g (the sphere hides the sun's centre: 0, else 1) and S_g = 1 − (r/D)³ (the
 * sphere's view factor from the ground point, see lumbra_scenes.augment.shadow_region). lumbra's:
 * σ_l and S_l, the ShadowCatcher's ratio over a white frame under a unit sun alone and a unit
 * sky alone. Each composite is the object-free 8-bit frame times (σ·A + S·B)/(A + B), encoded
 * as the canvas does, scored against the 8-bit truth frame with the object.
 *
 *   node --import tsx bench/augment/shadowBreakdown.ts [--scenes a,b] [--camera default]
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { differenceCiede2000 } from 'culori';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { linearToSrgb, SRGB8_TO_LINEAR } from '../../src/radiometry/srgb.js';
import { frameSunDirectionWorld } from '../../src/recording/frameSun.js';
import { pairMeasurements, samplePatches } from '../../src/recording/patchSamples.js';
import { startBrowserHarness } from '../../test/browser/harness.js';
import type { AugmentArgs, PageRender } from './augmentPage.js';
import { CONFIGURATIONS, type SceneFacts } from './configurations.js';
import { augment, flipRows, luminance, pageObjectOf, readF32, rgba8, type AugmentMeta } from './frames.js';
import { lightOf } from './light.js';
import { regions, type Regions } from './score.js';

const ROOT = new URL('../../', import.meta.url).pathname;
const OUT = join(ROOT, 'bench/augment/out');
const deltaE00 = differenceCiede2000();

function parseList(flag: string): string[] | null {
  const i = process.argv.indexOf(flag);
  return i >= 0 && process.argv[i + 1] ? process.argv[i + 1]!.split(',') : null;
}

/** Mean ΔE00 over the shadow region between two 8-bit RGBA images. */
function shadowDeltaE(a8: Uint8Array, t8: Uint8Array, r: Regions): number {
  const a = { mode: 'rgb' as const, r: 0, g: 0, b: 0 };
  const t = { mode: 'rgb' as const, r: 0, g: 0, b: 0 };
  let sum = 0;
  for (let p = 0; p < r.shadow.length; p++) {
    if (!r.shadow[p]) continue;
    a.r = a8[4 * p]! / 255;
    a.g = a8[4 * p + 1]! / 255;
    a.b = a8[4 * p + 2]! / 255;
    t.r = t8[4 * p]! / 255;
    t.g = t8[4 * p + 1]! / 255;
    t.b = t8[4 * p + 2]! / 255;
    sum += deltaE00(a, t);
  }
  return sum / r.shadowPixels;
}

/** frame·(σ·A + S·B)/(A + B) per channel, 8-bit sRGB RGBA. */
function composite(
  frame8: Uint8Array,
  sigma: Float32Array,
  share: Float32Array,
  a: Float32Array,
  b: Float32Array,
  extra?: Float32Array,
): Uint8Array {
  const out = new Uint8Array(frame8.length);
  for (let p = 0; p < frame8.length / 4; p++) {
    for (let c = 0; c < 3; c++) {
      const i = 3 * p + c;
      const before = a[i]! + b[i]!;
      const ratio =
        (before > 0 ? (sigma[i]! * a[i]! + share[i]! * b[i]!) / before : 1) + (extra ? extra[i]! : 0);
      const linear = Math.min(1, Math.max(0, SRGB8_TO_LINEAR[frame8[4 * p + c]!]! * ratio));
      out[4 * p + c] = Math.round(255 * linearToSrgb(linear));
    }
    out[4 * p + 3] = 255;
  }
  return out;
}

/** Per pixel and channel, the linear value of a white-frame catcher render (its ratio). */
function ratioOf(rgba: Uint8Array): Float32Array {
  const out = new Float32Array((rgba.length / 4) * 3);
  for (let p = 0; p < rgba.length / 4; p++)
    for (let c = 0; c < 3; c++) out[3 * p + c] = SRGB8_TO_LINEAR[rgba[4 * p + c]!]!;
  return out;
}

/** Mean of a per-pixel, per-channel field's luminance over the shadow region. */
function meanY(field: Float32Array, r: Regions): number {
  let sum = 0;
  for (let p = 0; p < r.shadow.length; p++)
    if (r.shadow[p]) sum += luminance([field[3 * p]!, field[3 * p + 1]!, field[3 * p + 2]!]);
  return sum / r.shadowPixels;
}

async function main(): Promise<void> {
  const scenes =
    parseList('--scenes') ?? (JSON.parse(readFileSync(join(OUT, 'scenes.json'), 'utf8')) as string[]);
  const cameraName = parseList('--camera')?.[0] ?? 'default';
  const lumbra = CONFIGURATIONS.find((c) => c.id === 'lumbra')!;
  const harness = await startBrowserHarness();
  const lines: string[] = [];
  const summary: {
    scene: string;
    object: string;
    parts: Record<string, number>;
    truthSunBounce: number;
    truthSkyBounce: number;
    skyOverSunEstimate: number;
    skyOverSunTrue: number;
  }[] = [];
  try {
    const page = await harness.openPage('/bench/augment/augmentPage.html', { width: 320, height: 240 });
    for (const scene of scenes) {
      const dir = join(OUT, scene);
      const meta = JSON.parse(readFileSync(join(dir, 'augment.json'), 'utf8')) as AugmentMeta;
      const { width: w, height: h } = meta;
      const n = w * h;
      const recording = readRecording(dir);
      const { manifest } = recording;
      const index = manifest.frames.findIndex((f) => String(f.ground_truth!.camera) === cameraName);
      const frame = manifest.frames[index]!;
      const truthLight = frame.ground_truth!;
      const eSun = truthLight.sun_irradiance as Rgb;
      const eSky = truthLight.sky_irradiance as Rgb;
      const image = await readFrameImage(recording, index);
      const sun = frameSunDirectionWorld(manifest, frame);
      const measured = pairMeasurements(samplePatches(image, manifest, index)).flatMap((p) =>
        p.measurement ? [p.measurement] : [],
      );
      const facts: SceneFacts = {
        groundMaterial: meta.ground_material,
        groundAlbedo: luminance(meta.ground_albedo),
        scene,
      };
      const light = lightOf(lumbra, measured, sun, image, facts, eSun, eSky);
      const frame8 = (await rgba8(join(dir, frame.image!))).data;
      const frameBase64 = Buffer.from(flipRows(frame8, w, h)).toString('base64');
      const white = Buffer.from(new Uint8Array(4 * n).fill(255)).toString('base64');
      const freeSun = readF32(join(dir, meta.free.sun), 3 * n);
      const freeSky = readF32(join(dir, meta.free.sky), 3 * n);
      const a = new Float32Array(3 * n);
      const b = new Float32Array(3 * n);
      const aEst = new Float32Array(3 * n);
      const bEst = new Float32Array(3 * n);
      const m = frame.camera.world_from_camera;
      const fx = frame.camera.intrinsics.fx;
      const fy = frame.camera.intrinsics.fy;
      const cosSun = Math.max(0, sun[1]!);
      for (let i = 0; i < 3 * n; i++) {
        a[i] = freeSun[i]! * eSun[i % 3]!;
        b[i] = freeSky[i]! * eSky[i % 3]!;
        // The catcher's own split on level open ground: (n·ŝ)E⊥sun and E⊥sky of the estimate.
        aEst[i] = cosSun * light.sun[i % 3]!;
        bEst[i] = light.sky[i % 3]!;
      }
      for (const object of meta.objects) {
        const coverage = readF32(join(dir, object.mask), n);
        const shadowMask = new Uint8Array(readFileSync(join(dir, object.shadow_mask)));
        const region = regions(w, h, coverage, shadowMask);
        const ext = frame.image!.endsWith('.jpg') ? 'jpg' : 'png';
        const truth8 = (await rgba8(join(dir, 'truth', `${object.name}-${cameraName}.${ext}`))).data;
        const objSun = readF32(join(dir, object.sun), 3 * n);
        const objSky = readF32(join(dir, object.sky), 3 * n);
        const sigmaT = new Float32Array(3 * n);
        const shareT = new Float32Array(3 * n);
        for (let i = 0; i < 3 * n; i++) {
          sigmaT[i] = freeSun[i]! > 0 ? objSun[i]! / freeSun[i]! : 1;
          shareT[i] = freeSky[i]! > 0 ? objSky[i]! / freeSky[i]! : 1;
        }
        // The geometric shadow and sky occlusion of the sphere at each pixel's ground point.
        const sigmaG = new Float32Array(3 * n).fill(1);
        const bounce = new Float32Array(3 * n);
        const bounceLit = new Float32Array(3 * n);
        const bounceSun = new Float32Array(3 * n);
        const truthSunBounce = new Float32Array(3 * n);
        const truthSkyBounce = new Float32Array(3 * n);
        const rhoG = meta.ground_albedo;
        const shareG = new Float32Array(3 * n).fill(1);
        const [cx, cy, cz] = object.center;
        const r = object.radius_m;
        for (let j = 0; j < h; j++)
          for (let i = 0; i < w; i++) {
            const u = (i + 0.5 - w / 2) / fx;
            const v = -(j + 0.5 - h / 2) / fy;
            const dx = m[0]! * u + m[4]! * v - m[8]!;
            const dy = m[1]! * u + m[5]! * v - m[9]!;
            const dz = m[2]! * u + m[6]! * v - m[10]!;
            if (dy >= 0) continue;
            const t = -m[13]! / dy;
            const gx = m[12]! + t * dx - cx;
            const gy = -cy;
            const gz = m[14]! + t * dz - cz;
            const bs = gx * sun[0]! + gy * sun[1]! + gz * sun[2]!;
            const dd = gx * gx + gy * gy + gz * gz;
            const blocked = bs < 0 && bs * bs - dd + r * r > 0;
            const occlusion = (r / Math.max(Math.sqrt(dd), r)) ** 3;
            const p = j * w + i;
            // The sphere's light on the ground point: its disc-averaged radiance toward it (a
            // Lambert sphere: sun by the phase law, sky and ground by the mean facing normal).
            const dist = Math.sqrt(dd);
            const vx = gx / dist;
            const vy = gy / dist;
            const vz = gz / dist;
            const cosAlpha = vx * sun[0]! + vy * sun[1]! + vz * sun[2]!;
            const alpha = Math.acos(Math.min(1, Math.max(-1, cosAlpha)));
            const phase = (Math.sin(alpha) + (Math.PI - alpha) * Math.cos(alpha)) / Math.PI;
            for (let c = 0; c < 3; c++) {
              sigmaG[3 * p + c] = blocked ? 0 : 1;
              shareG[3 * p + c] = 1 - occlusion;
              const eH = cosSun * eSun[c]! + eSky[c]!;
              const eGround = rhoG[c]! * eH;
              const eGroundShade = rhoG[c]! * eSky[c]!;
              const sunPart = eSun[c]! * (2 / 3) * phase;
              const skyPart = (eSky[c]! * (1 + (2 / 3) * vy)) / 2;
              bounce[3 * p + c] =
                (object.albedo[c]! *
                  occlusion *
                  (sunPart + skyPart + (eGroundShade * (1 - (2 / 3) * vy)) / 2)) /
                eH;
              bounceSun[3 * p + c] = (object.albedo[c]! * occlusion * sunPart) / eH;
              bounceLit[3 * p + c] =
                (object.albedo[c]! * occlusion * (sunPart + skyPart + (eGround * (1 - (2 / 3) * vy)) / 2)) /
                eH;
            }
          }
        for (let i = 0; i < 3 * n; i++) {
          const before = a[i]! + b[i]!;
          truthSunBounce[i] = before > 0 ? ((sigmaT[i]! - sigmaG[i]!) * a[i]!) / before : 0;
          truthSkyBounce[i] = before > 0 ? ((shareT[i]! - shareG[i]!) * b[i]!) / before : 0;
        }
        const parts = `bounce sun t/m ${meanY(truthSunBounce, region).toFixed(3)}/${meanY(bounceSun, region).toFixed(3)} sky+gnd t/m ${meanY(truthSkyBounce, region).toFixed(3)}/${(meanY(bounceLit, region) - meanY(bounceSun, region)).toFixed(3)}`;
        const pageObject = pageObjectOf(object);
        const render = lumbra.render as PageRender;
        const args = (frameRgbaBase64: string, sunE: Rgb, skyE: Rgb): AugmentArgs => ({
          width: w,
          height: h,
          frameRgbaBase64,
          worldFromCamera: m,
          focalYPx: fy,
          object: pageObject,
          render,
          daylight: {
            sunIrradiance: sunE,
            skyIrradiance: skyE,
            sunDirectionWorld: [sun[0]!, sun[1]!, sun[2]!],
          },
        });
        const sigmaL = ratioOf(await augment(page, args(white, [1, 1, 1], [0, 0, 0])));
        const shareL = ratioOf(await augment(page, args(white, [0, 0, 0], [1, 1, 1])));
        const actual = await augment(page, args(frameBase64, light.sun, light.sky));
        const withBounce = await augment(page, {
          ...args(frameBase64, light.sun, light.sky),
          render: { ...render, kind: 'lumbra', casterBounce: true },
        });
        if (process.argv.includes('--profile')) {
          // Mean ratio (luminance) per ring of ground distance D/r from the centre, in the shadow
          // region: truth (noise-free), lumbra, lumbra + casterAlbedo (composite / frame).
          const bins = new Map<number, number[]>();
          for (let j = 0; j < h; j++)
            for (let i = 0; i < w; i++) {
              const p = j * w + i;
              if (!region.shadow[p]) continue;
              const u = (i + 0.5 - w / 2) / fx;
              const v = -(j + 0.5 - h / 2) / fy;
              const dx = m[0]! * u + m[4]! * v - m[8]!;
              const dy = m[1]! * u + m[5]! * v - m[9]!;
              const dz = m[2]! * u + m[6]! * v - m[10]!;
              const t = -m[13]! / dy;
              const D = Math.hypot(m[12]! + t * dx - cx, cy, m[14]! + t * dz - cz) / r;
              const key = Math.min(6, Math.floor(D * 2) / 2);
              const y = (x: Uint8Array): number =>
                luminance([
                  SRGB8_TO_LINEAR[x[4 * p]!]!,
                  SRGB8_TO_LINEAR[x[4 * p + 1]!]!,
                  SRGB8_TO_LINEAR[x[4 * p + 2]!]!,
                ]);
              const yt = (k: number): number => {
                const i3 = 3 * p + k;
                return (sigmaT[i3]! * a[i3]! + shareT[i3]! * b[i3]!) / (a[i3]! + b[i3]!);
              };
              const yg = (k: number): number => {
                const i3 = 3 * p + k;
                return (sigmaG[i3]! * a[i3]! + shareG[i3]! * b[i3]!) / (a[i3]! + b[i3]!);
              };
              const sg = luminance([yg(0), yg(1), yg(2)]);
              const e = bins.get(key) ?? [0, 0, 0, 0, 0, 0, 0];
              e[0]! += 1;
              e[1]! += luminance([yt(0), yt(1), yt(2)]);
              e[2]! += y(actual) / y(frame8);
              e[3]! += y(withBounce) / y(frame8);
              e[4]! += y(truth8) / y(frame8);
              e[5]! += sg;
              bins.set(key, e);
            }
          for (const [k, e] of [...bins.entries()].sort((x, y) => x[0] - y[0]))
            process.stdout.write(
              `  D/r ${k.toFixed(1)} n=${e[0]} truth ${(e[1]! / e[0]!).toFixed(3)} (8-bit ${(e[4]! / e[0]!).toFixed(3)}) lumbra ${(e[2]! / e[0]!).toFixed(3)} +bounce ${(e[3]! / e[0]!).toFixed(3)} geometric ${(e[5]! / e[0]!).toFixed(3)}\n`,
            );
        }
        const rows: [string, number][] = [
          ['lumbra (page)', shadowDeltaE(actual, truth8, region)],
          ['lumbra + casterAlbedo (page)', shadowDeltaE(withBounce, truth8, region)],
          ['σl Sl, est. split', shadowDeltaE(composite(frame8, sigmaL, shareL, aEst, bEst), truth8, region)],
          ['σl Sl, true split', shadowDeltaE(composite(frame8, sigmaL, shareL, a, b), truth8, region)],
          ['σt Sl', shadowDeltaE(composite(frame8, sigmaT, shareL, a, b), truth8, region)],
          ['σl St', shadowDeltaE(composite(frame8, sigmaL, shareT, a, b), truth8, region)],
          ['σg Sg', shadowDeltaE(composite(frame8, sigmaG, shareG, a, b), truth8, region)],
          ['σg St', shadowDeltaE(composite(frame8, sigmaG, shareT, a, b), truth8, region)],
          ['σt Sg', shadowDeltaE(composite(frame8, sigmaT, shareG, a, b), truth8, region)],
          [
            'σg Sg +bounce(shade gnd)',
            shadowDeltaE(composite(frame8, sigmaG, shareG, a, b, bounce), truth8, region),
          ],
          [
            'σg Sg +bounce(lit gnd)',
            shadowDeltaE(composite(frame8, sigmaG, shareG, a, b, bounceLit), truth8, region),
          ],
          [
            'σl Sl +bounce(lit), est',
            shadowDeltaE(composite(frame8, sigmaL, shareL, aEst, bEst, bounceLit), truth8, region),
          ],
          ['σt St (floor)', shadowDeltaE(composite(frame8, sigmaT, shareT, a, b), truth8, region)],
        ];
        const means =
          `Δt ${(meanY(sigmaT, region) - meanY(sigmaG, region)).toFixed(3)}+${(meanY(shareT, region) - meanY(shareG, region)).toFixed(3)} model ${meanY(bounceLit, region).toFixed(3)} ` +
          `σ t/g/l ${meanY(sigmaT, region).toFixed(3)}/${meanY(sigmaG, region).toFixed(3)}/${meanY(sigmaL, region).toFixed(3)}  S t/g/l ${meanY(shareT, region).toFixed(3)}/${meanY(shareG, region).toFixed(3)}/${meanY(shareL, region).toFixed(3)}`;
        const split = `sky/sun est ${(luminance(light.sky) / luminance(light.sun)).toFixed(3)} true ${(luminance(eSky) / luminance(eSun)).toFixed(3)}`;
        const line = `${scene} ${object.name} px=${region.shadowPixels} ${split} | ${parts} | ${means}\n  ${rows.map(([k, v]) => `${k}: ${v.toFixed(2)}`).join(' | ')}`;
        lines.push(line);
        summary.push({
          scene,
          object: object.name,
          parts: Object.fromEntries(rows),
          truthSunBounce: meanY(truthSunBounce, region),
          truthSkyBounce: meanY(truthSkyBounce, region),
          skyOverSunEstimate: luminance(light.sky) / luminance(light.sun),
          skyOverSunTrue: luminance(eSky) / luminance(eSun),
        });
        process.stdout.write(line + '\n');
      }
    }
  } finally {
    await harness.close();
  }
  // The docs' table: per scene, the mean over the objects.
  const cols: [string, string][] = [
    ['lumbra (page)', 'lumbra today'],
    ['lumbra + casterAlbedo (page)', '+ `casterAlbedo`'],
    ['σt Sl', "truth's sun term, lumbra's sky"],
    ['σl St', "lumbra's sun term, truth's sky"],
    ['σg Sg', 'geometry only (no bounce), true split'],
    ['σl Sl, true split', "lumbra's σ and S, true split"],
    ['σt St (floor)', 'floor: the true ratio on the frame'],
  ];
  const scenesSeen = [...new Set(summary.map((r) => r.scene))];
  const mean = (xs: number[]): number => xs.reduce((a, b) => a + b, 0) / xs.length;
  const table = [
    `| scene | ${cols.map((c) => c[1]).join(' | ')} | truth's bounce: sun / sky term | E⊥sky/E⊥sun estimate (true) |`,
    `|---|${cols.map(() => '---:').join('|')}|---:|---:|`,
    ...scenesSeen.map((scene) => {
      const mine = summary.filter((r) => r.scene === scene);
      return `| ${scene} | ${cols.map(([k]) => mean(mine.map((r) => r.parts[k]!)).toFixed(2)).join(' | ')} | ${mean(mine.map((r) => r.truthSunBounce)).toFixed(3)} / ${mean(mine.map((r) => r.truthSkyBounce)).toFixed(3)} | ${mine[0]!.skyOverSunEstimate.toFixed(3)} (${mine[0]!.skyOverSunTrue.toFixed(3)}) |`;
    }),
    `| **mean** | ${cols.map(([k]) => mean(summary.map((r) => r.parts[k]!)).toFixed(2)).join(' | ')} | ${mean(summary.map((r) => r.truthSunBounce)).toFixed(3)} / ${mean(summary.map((r) => r.truthSkyBounce)).toFixed(3)} | |`,
  ].join('\n');
  console.log(table);
  if (!parseList('--scenes'))
    writeFileSync(
      join(ROOT, 'bench/results/augment-shadow-breakdown.json'),
      `${JSON.stringify({ camera: cameraName, rows: summary, table }, null, 1)}\n`,
    );
}

await main();
