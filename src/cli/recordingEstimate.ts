/**
 * `lumbra estimate --recording DIR`: the estimator on every frame of a recording, through the
 * temporal filter (unless --raw), as CSV; optionally an SVG plot of the result over time.
 *
 * One bad frame costs one frame: a frame that cannot be read (`unreadable-frame`), whose time or
 * place the solar position algorithm does not cover (`outside-solar-model`) or that comes after
 * the work budget ran out (`work-budget-reached`) gets its own row saying why, naming the file;
 * the others are estimated, and the exit status (4) says that some frames failed.
 *
 * The work budget bounds a recording however it was made: decoded pixels (a zip of 100 000 frames
 * each naming one large entry) and wall time. A frame naming the same image as the frame before
 * reuses its decode.
 */
import { stringify as stringifyCsv } from 'csv-stringify/sync';
import { writeFileSync } from 'node:fs';
import { DaylightFilter } from '../estimate/daylightFilter.js';
import { estimateDaylight } from '../estimate/estimateDaylight.js';
import { estimateDaylightWithSurfaces } from '../estimate/occluderBounceEstimate.js';
import type { Vec3 } from '../math/vec3.js';
import { readRegularFile, regularFileProblem } from '../node/boundedRead.js';
import { ImageDecodeError, type DecodedImage } from '../node/decodeImage.js';
import { readFrameImage, readRecording, RecordingFileError } from '../node/recordingFiles.js';
import { meanRelativeLuminance } from '../radiometry/luminance.js';
import type { Rgb } from '../radiometry/rgb.js';
import { frameSunDirectionWorld } from '../recording/frameSun.js';
import {
  frameTimeMs,
  recordingIsDirectLightOnly,
  type RecordingFrame,
  type RecordingManifest,
  type RecordingPlane,
} from '../recording/manifest.js';
import { pairMeasurements, samplePatches, type PatchSample } from '../recording/patchSamples.js';
import type { SkyVisibilitySource } from '../recording/patchSkyVisibility.js';
import { pairSurfacesOfFrame } from '../recording/patchSurfaces.js';
import { formatRecordingErrors, validateRecording } from '../recording/validate.js';
import { CliError, EXIT } from './cliError.js';
import type { CliIo } from './cliIo.js';
import { escapeControl, oneLine, shorten } from './errorLine.js';
import { irradiancePlotSvg, type PlotRow } from './irradiancePlot.js';
import { parseNumber } from './parseValues.js';
import { AUTO_COLUMNS, autoFramePairs, autoColumns } from './recordingAutoPairs.js';
import { checkGroundAlbedoPairs, withGroundAlbedo, type GroundAlbedoOption } from './groundAlbedoOption.js';

export const RECORDING_OPTIONS = {
  recording: { type: 'string' },
  raw: { type: 'boolean' },
  plot: { type: 'string' },
  'max-megapixels': { type: 'string' },
  'max-seconds': { type: 'string' },
  planes: { type: 'string' },
  'sky-visibility-from': { type: 'string' },
  'surface-light': { type: 'boolean' },
} as const;

/** Default work budget of one recording: decoded megapixels (10 000 frames of 1920×1080) … */
export const DEFAULT_MAX_RECORDING_MEGAPIXELS = 20_000;
/** … and seconds of wall time. */
export const DEFAULT_MAX_RECORDING_SECONDS = 3600;

/** The statuses of a frame that was not estimated, beside the estimator's own. */
export type FrameFailureStatus = 'unreadable-frame' | 'outside-solar-model' | 'work-budget-reached';

/** The columns of the per-frame CSV (true_* only where the recording has ground truth). */
export const RECORDING_CSV_COLUMNS = [
  'frame',
  'time',
  'status',
  'filter_status',
  'reason',
  'sun_r',
  'sun_g',
  'sun_b',
  'sky_r',
  'sky_g',
  'sky_b',
] as const;
export const RECORDING_TRUTH_COLUMNS = [
  'true_sun_r',
  'true_sun_g',
  'true_sun_b',
  'true_sky_r',
  'true_sky_g',
  'true_sky_b',
] as const;

/** The longest reason written into a CSV cell. */
const MAX_REASON_CHARS = 400;

/** The largest --planes file read (a few thousand polygons). */
const MAX_PLANES_FILE_BYTES = 16 * 1024 * 1024;

const SKY_VISIBILITY_SOURCES: readonly SkyVisibilitySource[] = ['recording', 'planes', 'tilt'];

/**
 * `--planes FILE.json`: a JSON array of planes in the recording format's `planes` shape, checked
 * by the recording validator as the manifest's own planes (version 3) would be.
 */
function readPlanesFile(file: string, manifest: RecordingManifest): RecordingPlane[] {
  const read = readRegularFile(file, MAX_PLANES_FILE_BYTES);
  if (!read.ok) throw new CliError(`--planes ${file}: ${read.why}`, EXIT.file);
  const text = new TextDecoder().decode(read.bytes);
  let planes: unknown;
  try {
    planes = JSON.parse(text);
  } catch (error) {
    throw new CliError(`--planes ${file}: not JSON (${(error as Error).message})`, 1);
  }
  const checked = validateRecording({ ...manifest, version: 3, planes }, file);
  if (!checked.ok) {
    const planeErrors = checked.errors.filter((e) => e.path === '' || e.path.startsWith('planes'));
    throw new CliError(
      `--planes: ${formatRecordingErrors(planeErrors.length > 0 ? planeErrors : checked.errors).replace(/\n+$/, '')}`,
      1,
    );
  }
  return checked.manifest.planes ?? [];
}

/** One line per patch: its V_s and where it came from (stderr, before the rows). */
function describeSkyVisibility(samples: readonly PatchSample[]): string {
  const parts = samples.map((s) => `${s.id} ${s.skyVisibility.toFixed(4)} (${s.skyVisibilitySource})`);
  return `lumbra estimate: sky visibility per patch: ${parts.join(', ')}\n`;
}

function truthOf(frame: RecordingFrame, key: 'sun_irradiance' | 'sky_irradiance'): Rgb | null {
  const value = frame.ground_truth?.[key];
  return Array.isArray(value) && value.length === 3 ? (value as Rgb) : null;
}

/** The six true_* cells of a frame: its ground truth, or empty cells where it has none. */
function truthColumns(frame: RecordingFrame): (string | number)[] {
  return [
    ...(truthOf(frame, 'sun_irradiance') ?? ['', '', '']),
    ...(truthOf(frame, 'sky_irradiance') ?? ['', '', '']),
  ];
}

/** A CSV cell that cannot drive a terminal and stays short. */
function reasonCell(text: string): string {
  return shorten(escapeControl(text), MAX_REASON_CHARS);
}

/** Why a frame could not be read, in one line naming the file. */
function frameProblem(error: RecordingFileError | ImageDecodeError): string {
  if (error instanceof ImageDecodeError) return error.message;
  const [first, ...rest] = error.errors;
  const text = first ? first.message : error.summary;
  return rest.length > 0 ? `${text} (and ${rest.length} more)` : text;
}

interface RecordingValues {
  recording?: string;
  raw?: boolean;
  plot?: string;
  'max-megapixels'?: string;
  'max-seconds'?: string;
  planes?: string;
  'sky-visibility-from'?: string;
  'surface-light'?: boolean;
  auto?: boolean;
}

/** The --plot target: a file name, not stdout (the CSV is there) nor a FIFO or device that would block. */
function checkPlotTarget(plot: string): void {
  if (plot === '-')
    throw new CliError('--plot -: standard output carries the CSV; give the SVG a file name', EXIT.usage);
  const problem = regularFileProblem(plot);
  if (problem !== null && !problem.startsWith('no such file'))
    throw new CliError(`--plot ${plot}: ${problem}`, EXIT.file);
}

export async function runRecordingEstimate(
  values: RecordingValues,
  scale: { meanAlbedo?: number; groundAlbedo?: number },
  groundAlbedo: GroundAlbedoOption | null,
  io: CliIo,
  nowMs: () => number = () => performance.now(),
): Promise<number> {
  if (values.plot !== undefined) checkPlotTarget(values.plot);
  const maxMegapixels =
    values['max-megapixels'] === undefined
      ? DEFAULT_MAX_RECORDING_MEGAPIXELS
      : parseNumber('--max-megapixels', values['max-megapixels'], { min: 0, max: 1e9, exclusiveMin: true });
  const maxSeconds =
    values['max-seconds'] === undefined
      ? DEFAULT_MAX_RECORDING_SECONDS
      : parseNumber('--max-seconds', values['max-seconds'], { min: 0, max: 1e9, exclusiveMin: true });
  const startMs = nowMs();
  const from = values['sky-visibility-from'] ?? 'recording';
  if (!(SKY_VISIBILITY_SOURCES as readonly string[]).includes(from))
    throw new CliError(
      `--sky-visibility-from: expected ${SKY_VISIBILITY_SOURCES.join(', ')}, got ${JSON.stringify(shorten(escapeControl(from), 80))}`,
    );
  const skyVisibilityFrom = from as SkyVisibilitySource;
  const recording = readRecording(values.recording!);
  const manifest: RecordingManifest =
    values.planes === undefined
      ? recording.manifest
      : { ...recording.manifest, planes: readPlanesFile(values.planes, recording.manifest) };
  if (values.auto && groundAlbedo && groundAlbedo.byPair.size > 0)
    throw new CliError(
      '--ground-albedo PAIR=…: --auto proposes its own pairs, which have no names; give one value for all',
    );
  checkGroundAlbedoPairs(groundAlbedo, [...new Set(manifest.patches.map((p) => p.pair))]);
  const surfaceLight = values['surface-light'] === true;
  if (surfaceLight && values.auto)
    throw new CliError("--surface-light: applies to the recording's own patches, not to --auto", EXIT.usage);
  if (surfaceLight && (manifest.planes ?? []).length === 0)
    throw new CliError(
      '--surface-light: the recording has no planes (format version 3) and no --planes was given: there are no surfaces to take the light of',
      EXIT.usage,
    );
  if (surfaceLight && groundAlbedo === null)
    throw new CliError(
      "--surface-light: needs --ground-albedo (the patches reflect ρ_g times the surfaces' light)",
      EXIT.usage,
    );
  if (surfaceLight && recordingIsDirectLightOnly(manifest))
    io.stderr.write(
      'lumbra estimate: --surface-light: the recording says its frames hold direct light only (app.light_transport "direct"): ' +
        'the light the planes would reflect is not in its pixels, and taking it off biases the estimate\n',
    );
  // Where V_s came from is said when there is a choice (planes, or a source asked for); a
  // recording with neither keeps stderr for problems.
  let describedSkyVisibility = manifest.planes === undefined && values['sky-visibility-from'] === undefined;
  const hasTruth = manifest.frames.some((f) => truthOf(f, 'sun_irradiance') || truthOf(f, 'sky_irradiance'));
  const header: string[] = [...RECORDING_CSV_COLUMNS];
  if (hasTruth) header.push(...RECORDING_TRUTH_COLUMNS);
  if (values.auto) header.push(...AUTO_COLUMNS);
  const rows: (string | number)[][] = [header];
  const plotRows: PlotRow[] = [];
  const filter = new DaylightFilter();
  const t0 = frameTimeMs(manifest.frames[0]!);
  let estimated = 0;
  let failed = 0;
  let firstFailure = '';
  let decodedPixels = 0;
  let budgetReached = '';
  let previous: { image: string; outcome: DecodedImage | ImageDecodeError } | null = null;

  const failedRow = (
    index: number,
    frame: RecordingFrame,
    timeMs: number,
    status: FrameFailureStatus,
    why: string,
  ) => {
    failed++;
    if (firstFailure === '') firstFailure = `frame ${index}: ${why}`;
    const held = filter.update({
      hasEstimate: false,
      status: 'invalid-input',
      reason: why,
      sunIrradiance: [0, 0, 0],
      skyIrradiance: [0, 0, 0],
    });
    const row: (string | number)[] = [
      index,
      Number.isFinite(timeMs) ? new Date(timeMs).toISOString() : String(frame.time_utc),
      status,
      values.raw ? '' : held.status,
      reasonCell(why),
      ...Array<string>(6).fill(''),
    ];
    if (hasTruth) row.push(...truthColumns(frame));
    if (values.auto) row.push(...autoColumns(null));
    rows.push(row);
  };

  for (const [index, frame] of manifest.frames.entries()) {
    const timeMs = frameTimeMs(frame);
    const elapsedS = (nowMs() - startMs) / 1000;
    if (budgetReached === '' && (decodedPixels > maxMegapixels * 1e6 || elapsedS > maxSeconds)) {
      budgetReached =
        decodedPixels > maxMegapixels * 1e6
          ? `the recording's work budget of ${maxMegapixels} decoded megapixels (--max-megapixels) was used up at frame ${index}`
          : `the recording's work budget of ${maxSeconds} s (--max-seconds) was used up at frame ${index}`;
    }
    if (budgetReached !== '') {
      failedRow(index, frame, timeMs, 'work-budget-reached', `${budgetReached}; this frame was not read`);
      continue;
    }
    let sun: Vec3;
    try {
      sun = frameSunDirectionWorld(manifest, frame);
    } catch (error) {
      if (!(error instanceof RangeError)) throw error;
      failedRow(
        index,
        frame,
        timeMs,
        'outside-solar-model',
        `the solar position algorithm does not cover this frame: ${error.message}`,
      );
      continue;
    }
    let image: DecodedImage;
    try {
      if (previous !== null && frame.image !== undefined && previous.image === frame.image) {
        // The image the frame before named, decoded once (or refused once, for what it is).
        if (previous.outcome instanceof Error) throw previous.outcome;
        image = previous.outcome;
        const { width, height } = frame.camera.intrinsics;
        if (image.width !== width || image.height !== height)
          throw new ImageDecodeError(
            frame.image,
            `is ${image.width}×${image.height}, but frames[${index}].camera.intrinsics are for ${width}×${height} pixels`,
          );
      } else {
        previous = null;
        try {
          image = await readFrameImage(recording, index);
        } catch (error) {
          // A file that cannot be decoded is refused once, whatever the frames naming it say.
          if (error instanceof ImageDecodeError && frame.image !== undefined)
            previous = { image: frame.image, outcome: error };
          throw error;
        }
        decodedPixels += image.width * image.height;
        if (frame.image !== undefined) previous = { image: frame.image, outcome: image };
      }
    } catch (error) {
      if (!(error instanceof RecordingFileError || error instanceof ImageDecodeError)) throw error;
      failedRow(index, frame, timeMs, 'unreadable-frame', frameProblem(error));
      continue;
    }
    // --auto: the recording's own patches are not used; the frame's proposals are (recordingAutoPairs.ts).
    const auto = values.auto ? autoFramePairs(image, manifest, frame, sun, skyVisibilityFrom) : null;
    let pairs: ReturnType<typeof pairMeasurements> = [];
    if (!auto) {
      const samples = samplePatches(image, manifest, index, { skyVisibilityFrom });
      if (!describedSkyVisibility) {
        io.stderr.write(describeSkyVisibility(samples));
        describedSkyVisibility = true;
      }
      pairs = pairMeasurements(samples);
    }
    const usable = auto?.pairs ?? pairs.flatMap((p) => (p.measurement ? [p.measurement] : []));
    const input = {
      pairs: withGroundAlbedo(usable, groundAlbedo),
      sunDirectionWorld: sun,
      frameMeanLuminance: meanRelativeLuminance(image),
      ...scale,
    };
    // --surface-light: the planes' light taken off the patches (faces measured in the frame
    // where it shows them, else modelled from the estimate: src/estimate/occluderBounce.ts).
    const estimate = surfaceLight
      ? estimateDaylightWithSurfaces(
          input,
          pairSurfacesOfFrame(
            image,
            manifest,
            index,
            pairs.filter((p) => p.measurement !== null),
          ),
        ).estimate
      : estimateDaylight(input);
    // The estimator only sees measurable pairs; say why the others were not.
    const unavailable = auto
      ? auto.unavailable
      : pairs.filter((p) => !p.measurement).map((p) => `pair ${p.pair}: ${p.reason}`);
    // With --auto and nothing proposed, "no pair was given" would mislead: say why none was found.
    const reason = (auto && usable.length === 0 ? unavailable : [estimate.reason, ...unavailable]).join('; ');
    const filtered = filter.update({ ...estimate, reason });
    const out = values.raw ? estimate : filtered;
    if (out.hasEstimate) estimated++;
    const sunE = out.hasEstimate ? out.sunIrradiance : null;
    const skyE = out.hasEstimate ? out.skyIrradiance : null;
    const row: (string | number)[] = [
      index,
      new Date(timeMs).toISOString(),
      estimate.status,
      values.raw ? '' : filtered.status,
      reasonCell(values.raw ? reason : filtered.reason === 'steady' ? reason : filtered.reason),
      ...(sunE ?? ['', '', '']),
      ...(skyE ?? ['', '', '']),
    ];
    if (hasTruth) row.push(...truthColumns(frame));
    if (auto) row.push(...autoColumns(auto.result));
    rows.push(row);
    plotRows.push({
      timeS: (timeMs - t0) / 1000,
      sun: sunE && [...sunE],
      sky: skyE && [...skyE],
      trueSun: truthOf(frame, 'sun_irradiance'),
      trueSky: truthOf(frame, 'sky_irradiance'),
    });
  }

  io.stdout.write(stringifyCsv(rows));
  if (values.plot !== undefined) {
    try {
      writeFileSync(
        values.plot,
        irradiancePlotSvg(plotRows, `lumbra estimate ${values.recording}${values.raw ? ' (raw)' : ''}`),
      );
    } catch (error) {
      throw new CliError(
        `--plot ${values.plot}: cannot be written (${(error as NodeJS.ErrnoException).code ?? (error as Error).message})`,
        EXIT.file,
      );
    }
  }
  const total = manifest.frames.length;
  if (failed === total) {
    io.stderr.write(
      `${oneLine(`lumbra estimate: no frame of ${values.recording} could be used (${firstFailure})`)}\n`,
    );
    return EXIT.file;
  }
  if (failed > 0) {
    io.stderr.write(
      `${oneLine(`lumbra estimate: ${failed} of ${total} frames could not be used, first ${firstFailure} (the status and reason columns say why)`)}\n`,
    );
    return EXIT.someFramesFailed;
  }
  if (estimated === 0) {
    io.stderr.write('lumbra estimate: no frame gave an estimate (the status and reason columns say why)\n');
    return EXIT.noEstimate;
  }
  return EXIT.ok;
}
