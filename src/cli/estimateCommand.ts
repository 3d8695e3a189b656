/**
 * `lumbra estimate`: sun and sky irradiance from an image (with patch rectangles) or from a
 * recording (one CSV row per frame).
 */
import { estimateDaylight, type DaylightEstimate } from '../estimate/estimateDaylight.js';
import { measurementFromStatistics } from '../estimate/patchMeasurement.js';
import type { PairInput } from '../estimate/pairAssessment.js';
import { meanRelativeLuminance } from '../radiometry/luminance.js';
import {
  patchStatistics,
  rectPixelIndices,
  type PatchStatistics,
  type PixelRect,
} from '../radiometry/patchStatistics.js';
import { decodeImageFile, MAX_IMAGE_BYTES, MAX_IMAGE_PIXELS } from '../node/decodeImage.js';
import { MEAN_ALBEDO_RANGE } from '../estimate/whiteBalance.js';
import { GROUND_ALBEDO_RANGE } from '../estimate/groundAlbedo.js';
import {
  checkGroundAlbedoPairs,
  GROUND_MATERIAL_LIST,
  parseGroundAlbedoOptions,
  withGroundAlbedo,
} from './groundAlbedoOption.js';
import type { Vec3 } from '../math/vec3.js';
import { CliError, EXIT, EXIT_STATUS_HELP } from './cliError.js';
import type { CliIo } from './cliIo.js';
import { imageJson } from './imageJson.js';
import { parseNumber, parseOptions, parseRect, parseVec3 } from './parseValues.js';
import {
  DEFAULT_MAX_RECORDING_MEGAPIXELS,
  DEFAULT_MAX_RECORDING_SECONDS,
  RECORDING_CSV_COLUMNS,
  RECORDING_OPTIONS,
  RECORDING_TRUTH_COLUMNS,
  runRecordingEstimate,
} from './recordingEstimate.js';
import { resolveSunDirection, SUN_DIRECTION_HELP, SUN_DIRECTION_OPTIONS } from './sunDirectionOptions.js';
import { autoPairs, type MeasuredPair } from './autoPairs.js';
import { proposalsJson } from './proposalsJson.js';

export const ESTIMATE_HELP = `Usage:
  lumbra estimate --image FILE --lit x,y,w,h --shadow x,y,w,h [--lit … --shadow …]
                  SUN [--normal x,y,z] [--sky-visibility-lit V] [--sky-visibility-shadow V]
                  [--mean-albedo A | --ground-albedo [PAIR=]A|MATERIAL …] [--linear]
  lumbra estimate --image FILE --auto SUN [--normal x,y,z] [--sky-visibility-lit V]
                  [--sky-visibility-shadow V] [--mean-albedo A | --ground-albedo [PAIR=]A|MATERIAL …] [--linear]
  lumbra estimate --recording DIR|FILE.zip [--auto] [--raw] [--plot FILE.svg]
                  [--mean-albedo A | --ground-albedo [PAIR=]A|MATERIAL …] [--max-megapixels N] [--max-seconds S]
                  [--planes FILE.json] [--sky-visibility-from recording|planes|tilt] [--surface-light]

Sun and sky irradiance, per channel, in the image's own linear units (Bertolini & Madsen 2020,
Eq. 8–13, with Eq. 13 corrected). Pairs: the n-th --lit goes with the n-th --shadow; each is a
sunlit and a shadowed patch of the same material. Rectangles are in pixels from the top-left.

Image: prints JSON {status, reason, sun: {irradiance, direction_world}, sky: {irradiance}, beta,
  pairs, warnings, image: {profile, orientation, …}}. Irradiances are null when there is no
  estimate (status says why).
  With --auto the pairs are found automatically (as 'lumbra propose' does) instead of --lit and
  --shadow: each proposed region is measured like a rectangle (its rect is its bounding box), and
  the JSON has a 'proposals' field ({status, reason, consensus_beta, analysis, pairs}) as well.
Recording: prints CSV, one row per frame:
  ${RECORDING_CSV_COLUMNS.join(',')}
  (temporally filtered unless --raw), plus, where the recording has ground truth,
  ${RECORDING_TRUTH_COLUMNS.join(',')}. A frame that could not be used has the status
  unreadable-frame, outside-solar-model or work-budget-reached and the reason names its file.
  With --auto, also auto_status,auto_pairs,auto_confidence.

Options:
  --image FILE               8-bit PNG or JPEG (sRGB, or an ICC profile such as Display P3 or
                             Adobe RGB, converted to sRGB primaries in linear light; EXIF
                             orientation applied); a 16-bit linear PNG with --linear. At most
                             ${MAX_IMAGE_PIXELS / 1e6} megapixels and ${MAX_IMAGE_BYTES / 1024 / 1024} MiB
  --lit x,y,w,h              a sunlit patch (repeat for more pairs)
  --shadow x,y,w,h           a shadowed patch of the same material (repeat)
  --auto                     find the pairs automatically instead (image or recording); in a
                             recording the pairs are proposed again on every frame, on the
                             frame's own ground plane view (pose, intrinsics) and sun
  --normal x,y,z             lit patches' normal, world frame (default 0,1,0: level ground)
  --sky-visibility-lit V     V_s of the lit patches, 0…1 (default (1 + cos t)/2 for --normal's
                             tilt t: 1 on level ground)
  --sky-visibility-shadow V  V'_s of the shadow patches, 0…1 (default 1)
  --mean-albedo A            the scene's mean albedo ρ̄ of Eq. 10, ${MEAN_ALBEDO_RANGE.min}…${MEAN_ALBEDO_RANGE.max} (default 0.25): the
                             whole frame's albedo × the share of open-ground light it gets, not
                             the ground's albedo (docs/rendering.md, "Absolute scale")
  --ground-albedo [PAIR=]A   the albedo of the pairs' ground, ${GROUND_ALBEDO_RANGE.min}…${GROUND_ALBEDO_RANGE.max}, or a material:
                             ${GROUND_MATERIAL_LIST}
                             (PAIR=: that pair only, by its recording name or image number 1, 2,
                             …; repeat for more). The absolute scale then comes from the lit
                             patches (Eq. 6), not from Eq. 10; grey-card and white-paper are
                             references laid down with both patches tapped on them, one part lit,
                             one in shadow
  --linear                   the image holds linear values (16-bit PNG)
  --recording DIR|FILE.zip   a lumbra recording (DIR/recording.json, or the .zip the app saves);
                             see docs/recording-format.md
  --raw                      recording: per-frame estimates without the temporal filter
  --plot FILE.svg            recording: also draw sun and sky irradiance over time
  --max-megapixels N         recording: decode at most N megapixels in all (default ${DEFAULT_MAX_RECORDING_MEGAPIXELS})
  --max-seconds S            recording: stop reading frames after S seconds (default ${DEFAULT_MAX_RECORDING_SECONDS})
  --planes FILE.json         recording: planar occluders (a JSON array in the format's "planes"
                             shape) to use instead of the recording's own
  --sky-visibility-from S    recording: the most trusted source of each patch's V_s: recording
                             (default: a patch's own sky_visibility, else from planes, else
                             (1 + cos t)/2 for its tilt), planes (ignore given values) or tilt;
                             stderr names each patch's V_s and its source
  --surface-light            recording: take the light the planes reflect onto the patches off
                             them before the solve (a sunlit wall's light is otherwise read as
                             sun); each face measured in the frame where it shows, unclipped,
                             else modelled (albedo 0.35). Needs planes and --ground-albedo
  --verbose                  on an error, list every problem
  -h, --help                 this text
${SUN_DIRECTION_HELP}
${EXIT_STATUS_HELP}`;

function describePatch(rect: PixelRect, stats: PatchStatistics) {
  return {
    rect: [rect.x, rect.y, rect.w, rect.h],
    mean: stats.mean,
    robust_mean: stats.robustMean,
    standard_deviation: stats.standardDeviation,
    pixels: stats.pixelCount,
    robust_pixels: stats.robustPixelCount,
    clipped_fraction: stats.clippedFraction,
  };
}

/** The weight-averaged β of the pairs that entered the estimate, or null when none did. */
function fusedBeta(estimate: DaylightEstimate): number[] | null {
  const used = estimate.pairs.filter((p) => p.weight > 0);
  const total = used.reduce((s, p) => s + p.weight, 0);
  if (!(total > 0)) return null;
  return [0, 1, 2].map((c) => used.reduce((s, p) => s + p.weight * p.beta[c]!, 0) / total);
}

const OPTIONS = {
  image: { type: 'string' },
  lit: { type: 'string', multiple: true },
  shadow: { type: 'string', multiple: true },
  normal: { type: 'string' },
  'sky-visibility-lit': { type: 'string' },
  'sky-visibility-shadow': { type: 'string' },
  'mean-albedo': { type: 'string' },
  'ground-albedo': { type: 'string', multiple: true },
  linear: { type: 'boolean' },
  auto: { type: 'boolean' },
  verbose: { type: 'boolean' },
  ...RECORDING_OPTIONS,
  ...SUN_DIRECTION_OPTIONS,
  help: { type: 'boolean', short: 'h' },
} as const;

export async function runEstimate(argv: string[], io: CliIo): Promise<number> {
  const values = parseOptions(argv, OPTIONS);
  if (values.help) {
    io.stdout.write(ESTIMATE_HELP);
    return 0;
  }
  const meanAlbedo =
    values['mean-albedo'] === undefined
      ? undefined
      : parseNumber('--mean-albedo', values['mean-albedo'], MEAN_ALBEDO_RANGE);
  const groundAlbedo = parseGroundAlbedoOptions(values['ground-albedo']);
  if (meanAlbedo !== undefined && groundAlbedo !== null)
    throw new CliError(
      'give --mean-albedo or --ground-albedo, not both: with the ground albedo the scale comes from the lit patches, and ρ̄ is not used',
    );
  const scale = {
    ...(meanAlbedo !== undefined && { meanAlbedo }),
    ...(groundAlbedo?.all !== undefined && { groundAlbedo: groundAlbedo.all }),
  };
  if (values.recording !== undefined) {
    if (values.image !== undefined) throw new CliError('give --image or --recording, not both');
    const imageOnly = (
      ['lit', 'shadow', 'normal', 'sky-visibility-lit', 'sky-visibility-shadow', 'linear'] as const
    ).filter((k) => values[k] !== undefined);
    if (imageOnly.length > 0)
      throw new CliError(
        `--${imageOnly.join(', --')} apply to --image only: a recording carries its own patches`,
      );
    return await runRecordingEstimate(values, scale, groundAlbedo, io);
  }
  if (values.image === undefined)
    throw new CliError(
      'give --image FILE (with --lit and --shadow) or --recording DIR; see lumbra estimate --help',
    );
  const recordingOnly = (['raw', 'plot', 'max-megapixels', 'max-seconds', 'surface-light'] as const).filter(
    (k) => values[k] !== undefined,
  );
  if (recordingOnly.length > 0)
    throw new CliError(`--${recordingOnly.join(', --')} apply to --recording only`);
  if (values.planes !== undefined || values['sky-visibility-from'] !== undefined)
    throw new CliError(
      '--planes and --sky-visibility-from apply to --recording only: an image has no world positions for its patches (give --sky-visibility-lit/--sky-visibility-shadow)',
    );
  const lits = values.lit ?? [];
  const shadows = values.shadow ?? [];
  if (values.auto && lits.length + shadows.length > 0)
    throw new CliError('--auto finds the pairs itself: give --auto or --lit/--shadow, not both');
  if (!values.auto && (lits.length === 0 || shadows.length === 0))
    throw new CliError('give at least one pair: --lit x,y,w,h --shadow x,y,w,h (or --auto)');
  if (lits.length !== shadows.length)
    throw new CliError(
      `every --lit needs a --shadow: got ${lits.length} --lit and ${shadows.length} --shadow`,
    );
  const litRects = lits.map((t, i) => parseRect(`--lit #${i + 1}`, t));
  const shadowRects = shadows.map((t, i) => parseRect(`--shadow #${i + 1}`, t));
  const normal: Vec3 = values.normal === undefined ? [0, 1, 0] : parseVec3('--normal', values.normal);
  if (!(Math.hypot(...normal) > 0)) throw new CliError('--normal: the vector has no length');
  // Undefined: the estimator takes the unoccluded sky of the normal's tilt, (1 + cos t)/2.
  const vLit =
    values['sky-visibility-lit'] === undefined
      ? undefined
      : parseNumber('--sky-visibility-lit', values['sky-visibility-lit'], { min: 0, max: 1 });
  const vShadow =
    values['sky-visibility-shadow'] === undefined
      ? 1
      : parseNumber('--sky-visibility-shadow', values['sky-visibility-shadow'], {
          min: 0,
          max: 1,
          exclusiveMin: true,
        });
  const sun = resolveSunDirection(values);

  // An ImageDecodeError (exit status 1) names the file; runCli reports it.
  const image = await decodeImageFile(values.image, { linear: values.linear ?? false });
  const statsOf = (rect: PixelRect, option: string) => {
    try {
      return patchStatistics(image, rectPixelIndices(image, rect));
    } catch (error) {
      throw new CliError(`${option}: ${(error as Error).message}`);
    }
  };
  const auto = values.auto
    ? autoPairs(image, {
        sunDirectionWorld: sun.sunDirectionWorld,
        litNormalWorld: normal,
        skyVisibilityLit: vLit,
        skyVisibilityShadow: vShadow,
      })
    : null;
  const measured: MeasuredPair[] =
    auto?.pairs ??
    litRects.map((rect, i) => {
      const lit = statsOf(rect, `--lit #${i + 1}`);
      const shadow = statsOf(shadowRects[i]!, `--shadow #${i + 1}`);
      const id = String(i + 1);
      const input: PairInput = {
        id,
        lit: measurementFromStatistics(lit),
        shadow: measurementFromStatistics(shadow),
        litNormalWorld: normal,
        ...(vLit !== undefined && { skyVisibilityLit: vLit }),
        skyVisibilityShadow: vShadow,
      };
      return {
        id,
        input,
        lit: { rect, stats: lit },
        shadow: { rect: shadowRects[i]!, stats: shadow },
      };
    });
  checkGroundAlbedoPairs(
    groundAlbedo,
    measured.map((m) => m.id),
  );
  const pairs = withGroundAlbedo(
    measured.map((m) => m.input),
    groundAlbedo,
  );
  const frameMeanLuminance = meanRelativeLuminance(image);
  const estimate = estimateDaylight({
    pairs,
    sunDirectionWorld: sun.sunDirectionWorld,
    frameMeanLuminance,
    ...scale,
  });

  // With --auto and nothing proposed, the proposals' own reason is the one that helps.
  const noAutoPair = auto !== null && auto.pairs.length === 0;
  const out = {
    status: estimate.status,
    reason: noAutoPair ? `no automatic pair (${auto.result.status}): ${auto.result.reason}` : estimate.reason,
    sun: {
      irradiance: estimate.hasEstimate ? estimate.sunIrradiance : null,
      direction_world: estimate.sunDirectionWorld,
      zenith: sun.zenithDeg,
      ...(Number.isFinite(sun.azimuthDeg) && { azimuth: sun.azimuthDeg }),
    },
    sky: { irradiance: estimate.hasEstimate ? estimate.skyIrradiance : null },
    beta: fusedBeta(estimate),
    sun_to_sky_ratio: estimate.hasEstimate ? estimate.sunToSkyRatio : null,
    frame_mean_luminance: frameMeanLuminance,
    white_balance_constant: estimate.whiteBalanceConstant,
    scale_source: estimate.scaleSource,
    ground_albedo: groundAlbedo ? pairs.map((p) => p.groundAlbedo ?? groundAlbedo.all ?? null) : null,
    image: imageJson(values.image, image),
    // Every pair the user gave is reported, also when the estimator had no use for it.
    pairs: measured.map((m, i) => {
      const p = estimate.pairs[i];
      return {
        id: m.id,
        status: p?.status ?? null,
        reason: p?.reason ?? `not assessed: ${estimate.reason}`,
        beta: p?.beta ?? null,
        sun_to_sky_ratio: p?.ratio ?? null,
        sun_to_sky_ratio_sigma: p?.ratioSigma ?? null,
        weight: p?.weight ?? 0,
        texture_ratio: p?.textureRatio ?? null,
        lit: describePatch(m.lit.rect, m.lit.stats),
        shadow: describePatch(m.shadow.rect, m.shadow.stats),
      };
    }),
    warnings: estimate.warnings,
    ...(auto && { proposals: proposalsJson(auto.result) }),
  };
  io.stdout.write(`${JSON.stringify(out, null, 2)}\n`);
  if (!estimate.hasEstimate) {
    io.stderr.write(`lumbra estimate: no estimate (${estimate.status}): ${out.reason}\n`);
    return EXIT.noEstimate;
  }
  return EXIT.ok;
}
