/**
 * The augmentation benchmark (`make bench-augment`, issue 11): lumbra's rendered augmentation
 * against path-traced truth. For every scene rendered by bench/augment/render_truth.py (Mitsuba 3,
 * bench/augment/out/<scene>/), every camera frame of its object-free recording (the live feed and
 * recorded JPEG footage), every virtual object and every configuration of configurations.ts:
 *
 * 1. the estimate as the command line and the app make it from the recording's patches
 *    (src/recording's patch sampling, estimateDaylight with the row's options);
 * 2. the object and its shadow drawn over the object-free frame, from the frame's camera, in
 *    headless Chromium (bench/augment/augmentPage.ts, WebGL2 on SwiftShader);
 * 3. scored against Mitsuba's render of the same view with the object in it, through the same
 *    camera (score.ts): object ΔE00 and luminance ratio, shadow region ΔE00, whole composite.
 *
 * Writes bench/results/augment.json, docs/augment.md (the table) and docs/images/augment-fig5.png
 * (the paper's Fig. 5: the virtual object beside the path-traced one, same view).
 *
 *   node --import tsx bench/augment/run.ts [--set cie12] [--scenes a,b] [--configs id,id [--merge]]
 *     [--figure-only | --report-only]
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { frameSunDirectionWorld } from '../../src/recording/frameSun.js';
import { pairMeasurements, samplePatches } from '../../src/recording/patchSamples.js';
import { startBrowserHarness } from '../../test/browser/harness.js';
import { machineDescription } from '../benchTools.js';
import { CONFIGURATIONS, type SceneFacts } from './configurations.js';
import {
  augment,
  combine,
  flipRows,
  luminance,
  pageObjectOf,
  readF32,
  rgba8,
  type AugmentMeta,
} from './frames.js';
import { lightOf } from './light.js';
import { writeFigure, type FigurePanel } from './figure.js';
import { writeReport } from './report.js';
import { regions, scoreFrame, type FrameScore } from './score.js';

const ROOT = new URL('../../', import.meta.url).pathname;
const OUT = join(ROOT, 'bench/augment/out');
/** The scene the figure shows (camera `default`), and the rows it shows beside Mitsuba's, in order. */
const FIGURE_SCENE = 'paving-z40';
const FIGURE_PANELS: Readonly<Record<string, FigurePanel['label']>> = {
  lumbra: 'lumbra today',
  'ground-albedo-bounce-environment': 'lumbra + ground',
  'three-typical': 'three.js',
};

export interface ResultRow extends FrameScore {
  scene: string;
  camera: string;
  object: string;
  config: string;
  estimateStatus: string;
  sunIrradiance: Rgb;
  skyIrradiance: Rgb;
  trueSunIrradiance: Rgb;
  trueSkyIrradiance: Rgb;
  objectPixels: number;
  shadowPixels: number;
}

function parseList(flag: string): string[] | null {
  const i = process.argv.indexOf(flag);
  return i >= 0 && process.argv[i + 1] ? process.argv[i + 1]!.split(',') : null;
}

/** --set NAME: another scene set (scenes-NAME.json, bench/results/augment-NAME.json). */
const SET = parseList('--set')?.[0];
const RESULTS_FILE = join(ROOT, `bench/results/augment${SET ? `-${SET}` : ''}.json`);

interface Results {
  machine: string;
  elapsed_s: number;
  run_note?: string;
  scenes: { scene: string }[];
  rows: ResultRow[];
}

/** --report-only: the tables again from the results file's rows (no rendering). */
function reportOnly(): void {
  const results = JSON.parse(readFileSync(RESULTS_FILE, 'utf8')) as Results;
  const metas = results.scenes.map(
    (s) => JSON.parse(readFileSync(join(OUT, s.scene, 'augment.json'), 'utf8')) as AugmentMeta,
  );
  const ids = new Set(results.rows.map((r) => r.config));
  writeReport({
    rows: results.rows,
    configs: CONFIGURATIONS.filter((c) => ids.has(c.id)),
    metas,
    machine: results.machine,
    elapsedS: results.elapsed_s,
    figure: null,
    root: ROOT,
    ...(SET ? { set: SET } : {}),
    ...(results.run_note ? { runNote: results.run_note } : {}),
  });
}

async function main(): Promise<void> {
  if (process.argv.includes('--report-only')) return reportOnly();
  const listed = JSON.parse(
    readFileSync(join(OUT, `scenes${SET ? `-${SET}` : ''}.json`), 'utf8'),
  ) as string[];
  const scenes = parseList('--scenes') ?? listed;
  const configIds = parseList('--configs');
  // The CIE-sky rows belong to the CIE set (their truth has that sky): off the main set by default.
  const configs = CONFIGURATIONS.filter((c) =>
    configIds ? configIds.includes(c.id) : SET !== undefined || !c.id.endsWith('-cie'),
  );
  const started = performance.now();
  const harness = await startBrowserHarness();
  const rows: ResultRow[] = [];
  const panels: FigurePanel[] = [];
  let metaOfAll: AugmentMeta[] = [];
  try {
    const page = await harness.openPage('/bench/augment/augmentPage.html', { width: 320, height: 240 });
    for (const scene of scenes) {
      const dir = join(OUT, scene);
      if (!existsSync(join(dir, 'augment.json')))
        throw new Error(
          `${dir}: no augment.json; run bench/augment/render_truth.py first (make bench-augment does)`,
        );
      const meta = JSON.parse(readFileSync(join(dir, 'augment.json'), 'utf8')) as AugmentMeta;
      metaOfAll = [...metaOfAll, meta];
      const { width, height } = meta;
      const n = width * height;
      const recording = readRecording(dir);
      const { manifest } = recording;
      const facts: SceneFacts = {
        groundMaterial: meta.ground_material,
        groundAlbedo: luminance(meta.ground_albedo),
        scene,
      };
      for (const [index, frame] of manifest.frames.entries()) {
        const truth = frame.ground_truth!;
        const camera = String(truth.camera);
        const eSun = truth.sun_irradiance as Rgb;
        const eSky = truth.sky_irradiance as Rgb;
        const image = await readFrameImage(recording, index);
        const sun = frameSunDirectionWorld(manifest, frame);
        const samples = samplePatches(image, manifest, index);
        const pairSamples = pairMeasurements(samples).filter((p) => p.measurement !== null);
        const measured = pairSamples.map((p) => p.measurement!);
        const frameRgba = await rgba8(join(dir, frame.image!));
        const frameBase64 = Buffer.from(flipRows(frameRgba.data, width, height)).toString('base64');
        for (const object of meta.objects) {
          const coverage = readF32(join(dir, object.mask), n);
          // The view with the object through this frame's camera (render_truth.py).
          const truthFile = join(
            dir,
            'truth',
            `${object.name}-${camera}.${frame.image!.endsWith('.jpg') ? 'jpg' : 'png'}`,
          );
          const truthRgba = (await rgba8(truthFile)).data;
          const truthNoiseFree = combine(
            readF32(join(dir, object.sun), 3 * n),
            readF32(join(dir, object.sky), 3 * n),
            eSun,
            eSky,
          );
          const shadowMask = new Uint8Array(readFileSync(join(dir, object.shadow_mask)));
          const region = regions(width, height, coverage, shadowMask);
          const pageObject = pageObjectOf(object);
          for (const config of configs) {
            const daylight = lightOf(config, measured, sun, image, facts, eSun, eSky, {
              image,
              manifest,
              frameIndex: index,
              pairSamples,
              objectFootWorld: [object.center[0], 0, object.center[2]],
            });
            const augmented =
              config.render.kind === 'none'
                ? frameRgba.data
                : await augment(page, {
                    width,
                    height,
                    frameRgbaBase64: frameBase64,
                    worldFromCamera: frame.camera.world_from_camera,
                    focalYPx: frame.camera.intrinsics.fy,
                    object: pageObject,
                    render: config.render,
                    ...(daylight.occluderIrradiance && {
                      occluderIrradiance: daylight.occluderIrradiance,
                      catcherSkyVisibility: daylight.occluderSkyVisibility!,
                    }),
                    daylight: {
                      sunIrradiance: daylight.sun,
                      skyIrradiance: daylight.sky,
                      sunDirectionWorld: [sun[0], sun[1], sun[2]],
                      groundRadianceLit: daylight.groundLit,
                      groundRadianceShadow: daylight.groundShadow,
                    },
                  });
            const score = scoreFrame(augmented, truthRgba, region, truthNoiseFree);
            rows.push({
              scene,
              camera,
              object: object.name,
              config: config.id,
              estimateStatus: daylight.status,
              sunIrradiance: daylight.sun,
              skyIrradiance: daylight.sky,
              trueSunIrradiance: eSun,
              trueSkyIrradiance: eSky,
              objectPixels: region.objectPixels,
              shadowPixels: region.shadowPixels,
              ...score,
            });
            const panel = FIGURE_PANELS[config.id];
            if (scene === FIGURE_SCENE && camera === 'default' && panel)
              panels.push({
                object: object.name,
                label: panel,
                rgba: augmented,
                width,
                height,
                center: object.center,
                region,
              });
            if (scene === FIGURE_SCENE && camera === 'default' && config.id === configs[0]!.id)
              panels.push({
                object: object.name,
                label: 'Mitsuba',
                rgba: truthRgba,
                width,
                height,
                center: object.center,
                region,
              });
          }
        }
        process.stderr.write(`${scene} ${camera}: ${((performance.now() - started) / 1000).toFixed(0)} s\n`);
      }
    }
    const elapsedS = (performance.now() - started) / 1000;
    const machine = `${machineDescription()}; headless Chromium ${harness.browser.version()}, WebGL2 on SwiftShader`;
    // The figure only from a run that has all its panels (a partial --configs run leaves it).
    const complete = Object.keys(FIGURE_PANELS).every((id) => configs.some((c) => c.id === id));
    const figure =
      panels.length > 0 && complete && !SET
        ? await writeFigure(panels, join(ROOT, 'docs/images/augment-fig5.png'))
        : null;
    if (process.argv.includes('--figure-only')) return;
    // --merge: this run's rows replace those of the same configurations in the results file; the
    // other rows (and the first run's machine and time) are kept.
    if (process.argv.includes('--merge') && existsSync(RESULTS_FILE)) {
      const old = JSON.parse(readFileSync(RESULTS_FILE, 'utf8')) as Results;
      const ran = new Set(configs.map((c) => c.id));
      const merged = [...old.rows.filter((r) => !ran.has(r.config)), ...rows];
      const ids = new Set(merged.map((r) => r.config));
      const note = `${old.run_note ?? `${old.elapsed_s} s for the first full run`}; ${[...ran].join(', ')} re-run in ${Math.round(elapsedS)} s`;
      writeReport({
        rows: merged,
        configs: CONFIGURATIONS.filter((c) => ids.has(c.id)),
        metas: metaOfAll,
        machine: old.machine,
        elapsedS: old.elapsed_s,
        figure,
        root: ROOT,
        runNote: note,
        ...(SET ? { set: SET } : {}),
      });
    } else
      writeReport({
        rows,
        configs,
        metas: metaOfAll,
        machine,
        elapsedS,
        figure,
        root: ROOT,
        ...(SET ? { set: SET } : {}),
      });
  } finally {
    await harness.close();
  }
}

await main();
