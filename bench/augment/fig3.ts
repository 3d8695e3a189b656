/**
 * The paper's Fig. 3 regenerated (docs/images/augment-fig3.png): the sun's and the sky's
 * contributions on their own, for one view of the augmentation benchmark (scene paving-z40,
 * camera `default`, the grey Lambertian sphere). Left: Mitsuba's path-traced view with the object
 * under the unit sun alone and the unit sky alone (render_truth.py's raw renders), times the
 * frame's true E⊥sun and E⊥sky in its camera units, encoded to sRGB; right: lumbra/three drawing
 * the object and its shadow over the object-free view under that light alone (the same renders
 * without the object), with the light lumbra estimates from the frame's patches (`groundAlbedo`
 * known, `casterAlbedo` on) and the other term set to zero.
 *
 *   node --import tsx bench/augment/fig3.ts
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { linearToSrgb } from '../../src/radiometry/srgb.js';
import { frameSunDirectionWorld } from '../../src/recording/frameSun.js';
import { pairMeasurements, samplePatches } from '../../src/recording/patchSamples.js';
import { startBrowserHarness } from '../../test/browser/harness.js';
import type { PageRender } from './augmentPage.js';
import { CONFIGURATIONS, type SceneFacts } from './configurations.js';
import { writeFigure, type FigurePanel } from './figure.js';
import { augment, flipRows, luminance, pageObjectOf, readF32, type AugmentMeta } from './frames.js';
import { lightOf } from './light.js';
import { regions } from './score.js';

const ROOT = new URL('../../', import.meta.url).pathname;
const SCENE = 'paving-z40';
const OBJECT = 'grey-diffuse';

/** linear H×W×3 × e per channel → 8-bit sRGB RGBA (rows top to bottom). */
function encode(linear: Float32Array, e: Readonly<Rgb>): Uint8Array {
  const n = linear.length / 3;
  const out = new Uint8Array(4 * n);
  for (let p = 0; p < n; p++) {
    for (let c = 0; c < 3; c++)
      out[4 * p + c] = Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear[3 * p + c]! * e[c]!))));
    out[4 * p + 3] = 255;
  }
  return out;
}

async function main(): Promise<void> {
  const dir = join(ROOT, 'bench/augment/out', SCENE);
  const meta = JSON.parse(readFileSync(join(dir, 'augment.json'), 'utf8')) as AugmentMeta;
  const { width: w, height: h } = meta;
  const n = w * h;
  const recording = readRecording(dir);
  const index = recording.manifest.frames.findIndex((f) => String(f.ground_truth!.camera) === 'default');
  const frame = recording.manifest.frames[index]!;
  const eSun = frame.ground_truth!.sun_irradiance as Rgb;
  const eSky = frame.ground_truth!.sky_irradiance as Rgb;
  const image = await readFrameImage(recording, index);
  const sun = frameSunDirectionWorld(recording.manifest, frame);
  const measured = pairMeasurements(samplePatches(image, recording.manifest, index)).flatMap((p) =>
    p.measurement ? [p.measurement] : [],
  );
  const facts: SceneFacts = {
    groundMaterial: meta.ground_material,
    groundAlbedo: luminance(meta.ground_albedo),
    scene: SCENE,
  };
  const config = CONFIGURATIONS.find((c) => c.id === 'ground-albedo')!;
  const light = lightOf(config, measured, sun, image, facts, eSun, eSky);
  const object = meta.objects.find((o) => o.name === OBJECT)!;
  const region = regions(
    w,
    h,
    readF32(join(dir, object.mask), n),
    new Uint8Array(readFileSync(join(dir, object.shadow_mask))),
  );
  const render: PageRender = { kind: 'lumbra', casterBounce: true };
  const harness = await startBrowserHarness();
  const panels: FigurePanel[] = [];
  try {
    const page = await harness.openPage('/bench/augment/augmentPage.html', { width: w, height: h });
    for (const part of ['sun', 'sky'] as const) {
      const e = part === 'sun' ? eSun : eSky;
      const free = encode(readF32(join(dir, meta.free[part]), 3 * n), e);
      const truth = encode(readF32(join(dir, object[part]), 3 * n), e);
      const zero: Rgb = [0, 0, 0];
      const drawn = await augment(page, {
        width: w,
        height: h,
        frameRgbaBase64: Buffer.from(flipRows(free, w, h)).toString('base64'),
        worldFromCamera: frame.camera.world_from_camera,
        focalYPx: frame.camera.intrinsics.fy,
        object: pageObjectOf(object),
        render,
        daylight: {
          sunIrradiance: part === 'sun' ? light.sun : zero,
          skyIrradiance: part === 'sky' ? light.sky : zero,
          sunDirectionWorld: [sun[0]!, sun[1]!, sun[2]!],
        },
      });
      const common = { object: part, width: w, height: h, center: object.center, region };
      panels.push({ ...common, label: 'Mitsuba', rgba: truth }, { ...common, label: 'lumbra', rgba: drawn });
    }
  } finally {
    await harness.close();
  }
  const file = await writeFigure(panels, join(ROOT, 'docs/images/augment-fig3.png'), ['Mitsuba', 'lumbra']);
  console.log(
    `${file}: estimate E⊥sun ${light.sun.map((x) => x.toFixed(3)).join(' ')} (true ${eSun.map((x) => x.toFixed(3)).join(' ')}), E⊥sky ${light.sky.map((x) => x.toFixed(3)).join(' ')} (true ${eSky.map((x) => x.toFixed(3)).join(' ')})`,
  );
}

await main();
