/**
 * The rendered recordings (Mitsuba stills in test/fixtures/scenes, the bundled sample): the sun/sky
 * ratio error E⊥sun/E⊥sky against the renderer's ground truth, with automatic pairs and with the
 * recording's own tapped patches, frame by frame.
 *
 * Sky visibility: the tapped patches carry the ray-traced V_s of their patch; the automatic pairs
 * know none (the default, V = 1, open ground), and Eq. 8's ratio scales with it ((V' − β·V)/(β·n·s)),
 * so these rows are scored: tapped with the recording's V, tapped with V = 1, automatic with V = 1
 * (no planes known); as a diagnostic that isolates the regions from V, automatic with the V of the
 * recording's first pair; and the way users get it where planes are known (AR, a version 3
 * recording, --planes): automatic pairs by `estimate --recording --auto`'s own autoFramePairs with
 * the scene's planes, which both keep the pixels that see a plane out of the proposals and give
 * each region V = regionSkyVisibility over its ground ("auto, V from planes"), next to the tapped
 * patches with V from the same planes (how far the planes alone are from the ray-traced V).
 *
 * Each "auto, V from planes" figure is also scored with each fusion variant (fusionVariants.ts:
 * with and without the regions' correlated texture variance and the proposals' confidence).
 *
 * The planes: a version 3 recording's own (the sample's courtyard, the held-out stills); the
 * committed stills were written before version 3, so their generator's boxes (and the slope
 * still's bank) come from bench/auto/planes/<name>.json
 * (bench/auto/scene_planes.py, the generator's own geometry); the canopies' legs and the
 * courtyard's person and lamp are cylinders and spheres, not planes, and stay out.
 */
import { existsSync, readFileSync } from 'node:fs';
import pngjs from 'pngjs';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import { autoFramePairs } from '../../src/cli/recordingAutoPairs.js';
import { proposalsPairInputs } from '../../src/pairs/pairInputs.js';
import type { RecordingPlane } from '../../src/recording/manifest.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { pairMeasurements, samplePatches } from '../../src/recording/patchSamples.js';
import type { Vec3 } from '../../src/math/vec3.js';
import type { PairProposals } from '../../src/pairs/proposal.js';
import { FUSION_VARIANTS, fusionVariant, type FusionVariant } from './fusionVariants.js';

/**
 * The generator's shadow mask of a frame (shadow_masks.py): 255 shadowed ground, 0 lit ground, 128
 * not ground. `maskFile`: a still's own (the held-out stills carry theirs, mask.png).
 */
function truthMask(name: string, frame: number, maskFile?: string): Uint8Array | null {
  const file =
    maskFile ??
    new URL(
      `masks/${name === 'sample' ? `sample-${String(frame).padStart(4, '0')}` : name}.png`,
      import.meta.url,
    ).pathname;
  if (!existsSync(file)) return null;
  const png = pngjs.PNG.sync.read(readFileSync(file));
  return Uint8Array.from({ length: png.width * png.height }, (_, p) => png.data[p * 4]!);
}

/** IoU of the proposed shadow mask with the shadowed ground, and the share of it that is not ground. */
function maskScores(result: PairProposals, truth: Uint8Array): { iou: number; offGround: number } {
  const { width: aw, blockPx, fullWidth, fullHeight } = result.analysis;
  let inter = 0;
  let union = 0;
  let proposed = 0;
  let off = 0;
  for (let y = 0; y < fullHeight; y++) {
    for (let x = 0; x < fullWidth; x++) {
      const a = result.shadowMask[Math.floor(y / blockPx) * aw + Math.floor(x / blockPx)] ?? 0;
      const t = truth[y * fullWidth + x]!;
      if (a) proposed++;
      if (a && t === 128) off++;
      if (a && t === 255) inter++;
      if (a || t === 255) union++;
    }
  }
  return { iou: union > 0 ? inter / union : 0, offGround: proposed > 0 ? off / proposed : 0 };
}

export interface FrameScore {
  recording: string;
  frame: number;
  cloudCover: number;
  autoStatus: string;
  proposals: number;
  /** Worst-channel |ratio / true ratio − 1|, or null when that row had no estimate. */
  tapped: number | null;
  tappedV1: number | null;
  auto: number | null;
  autoWithTappedV: number | null;
  /** With the scene's planes: tapped patches with V from them; automatic pairs as `estimate --recording --auto` makes them. */
  tappedVPlanes: number | null;
  autoVPlanes: number | null;
  /** The same from the best proposal alone. */
  autoVPlanesBest: number | null;
  /** autoVPlanes with each fusion variant (fusionVariants.ts: which weighting terms enter). */
  autoVPlanesByFusion: Record<FusionVariant, number | null>;
  autoPlanesStatus: string;
  /** Per proposal with planes: its regions' V (lit, shadow). */
  autoPlanesV: [number, number][];
  proposeMs: number;
  /** Against the generator's mask (sunny frames that have one): IoU with the shadowed ground, share off the ground. */
  maskIoU: number | null;
  maskOffGround: number | null;
  /** The same for the proposals made with the planes. */
  maskIoUPlanes: number | null;
  maskOffGroundPlanes: number | null;
}

/** The scene's planes (bench/auto/planes, written by scene_planes.py), or the manifest's own. */
function scenePlanes(name: string): RecordingPlane[] | undefined {
  const file = new URL(`planes/${name}.json`, import.meta.url).pathname;
  if (!existsSync(file)) return undefined;
  return (JSON.parse(readFileSync(file, 'utf8')) as { planes: RecordingPlane[] }).planes;
}

function ratioError(pairs: PairInput[], sun: Vec3, luminance: number, truth: Rgb): number | null {
  if (pairs.length === 0) return null;
  const e = estimateDaylight({ pairs, sunDirectionWorld: sun, frameMeanLuminance: luminance });
  if (!e.hasEstimate) return null;
  return Math.max(...[0, 1, 2].map((c) => Math.abs(e.sunToSkyRatio[c]! / truth[c]! - 1)));
}

export async function scoreRecording(
  dir: string,
  name: string,
  frameStep = 1,
  maskFile?: string,
): Promise<FrameScore[]> {
  const recording = readRecording(dir);
  const { manifest } = recording;
  const planes = manifest.planes ?? scenePlanes(name);
  const withPlanes = planes ? { ...manifest, version: 3 as const, planes } : null;
  const out: FrameScore[] = [];
  for (let index = 0; index < manifest.frames.length; index += frameStep) {
    const frame = manifest.frames[index]!;
    const truth = frame.ground_truth;
    const sunIrr = truth?.sun_irradiance;
    const skyIrr = truth?.sky_irradiance;
    const sun = frame.sun_direction_world;
    if (!sunIrr || !skyIrr || !sun) continue;
    const trueRatio = [0, 1, 2].map((c) => sunIrr[c]! / skyIrr[c]!) as Rgb;
    const image = await readFrameImage(recording, index);
    const luminance = meanRelativeLuminance(image);
    const tapped = pairMeasurements(samplePatches(image, manifest, index)).flatMap((p) =>
      p.measurement ? [p.measurement as PairInput] : [],
    );
    const tappedV1 = tapped.map((p) => ({ ...p, skyVisibilityLit: 1, skyVisibilityShadow: 1 }));
    const t0 = performance.now();
    const proposals = proposePairs({
      image,
      sunDirectionWorld: sun,
      groundView: {
        kind: 'camera',
        worldFromCamera: frame.camera.world_from_camera,
        intrinsics: frame.camera.intrinsics,
        plane: manifest.ground_plane,
      },
    });
    const proposeMs = performance.now() - t0;
    const auto = proposalsPairInputs(proposals, image);
    const v = tapped[0];
    const autoV = proposalsPairInputs(proposals, image, {
      skyVisibilityLit: v?.skyVisibilityLit,
      skyVisibilityShadow: v?.skyVisibilityShadow,
    });
    const planesAuto = withPlanes ? autoFramePairs(image, withPlanes, frame, sun) : null;
    const tappedPlanes = withPlanes
      ? pairMeasurements(samplePatches(image, withPlanes, index, { skyVisibilityFrom: 'planes' })).flatMap(
          (p) => (p.measurement ? [p.measurement as PairInput] : []),
        )
      : [];
    const cloud = typeof truth.cloud_cover === 'number' ? truth.cloud_cover : 0;
    const mask = cloud === 0 ? truthMask(name, index, maskFile) : null;
    const scores = mask ? maskScores(proposals, mask) : null;
    const scoresPlanes = mask && planesAuto ? maskScores(planesAuto.result, mask) : null;
    out.push({
      recording: name,
      frame: index,
      cloudCover: cloud,
      autoStatus: proposals.status,
      proposals: proposals.proposals.length,
      tapped: ratioError(tapped, sun, luminance, trueRatio),
      tappedV1: ratioError(tappedV1, sun, luminance, trueRatio),
      auto: ratioError(auto, sun, luminance, trueRatio),
      autoWithTappedV: ratioError(autoV, sun, luminance, trueRatio),
      tappedVPlanes: withPlanes ? ratioError(tappedPlanes, sun, luminance, trueRatio) : null,
      autoVPlanes: planesAuto ? ratioError(planesAuto.pairs, sun, luminance, trueRatio) : null,
      autoVPlanesBest: planesAuto
        ? ratioError(planesAuto.pairs.slice(0, 1), sun, luminance, trueRatio)
        : null,
      autoVPlanesByFusion: Object.fromEntries(
        FUSION_VARIANTS.map((v) => [
          v,
          planesAuto ? ratioError(fusionVariant(planesAuto.pairs, v), sun, luminance, trueRatio) : null,
        ]),
      ) as Record<FusionVariant, number | null>,
      autoPlanesStatus: planesAuto?.result.status ?? '—',
      autoPlanesV: planesAuto?.skyVisibility.map((v) => [v.lit.skyVisibility, v.shadow.skyVisibility]) ?? [],
      proposeMs,
      maskIoU: scores?.iou ?? null,
      maskOffGround: scores?.offGround ?? null,
      maskIoUPlanes: scoresPlanes?.iou ?? null,
      maskOffGroundPlanes: scoresPlanes?.offGround ?? null,
    });
  }
  return out;
}
