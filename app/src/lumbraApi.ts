/**
 * `window.lumbra`: the page's automation interface (documented in docs/app.md). `estimate` is
 * one object updated in place after every estimate (read it, copy what you keep); an `estimate`
 * event on `events` fires after each update. Controls drive the same code as the buttons.
 */
import type { LumbraAutoApi } from './auto/autoControl.js';
import type {
  DaylightFilterStatus,
  EstimateStatus,
  RecordingFrame,
  ScaleSource,
  Vec3,
} from '../../src/index.js';
import type { EstimateEvent } from '../../src/gpu/index.js';
import type { PlotView } from './view/irradiancePlot.js';
import type { PatchLabelView } from './view/patchLabels.js';
import type { LumbraXrState } from './xr/xrState.js';

export type AppModeKind = 'starting' | 'playback' | 'camera' | 'xr';

export interface LumbraEstimate {
  /** Estimates made since the mode started. */
  count: number;
  /** The recording frame (playback) or the camera frame number (camera, XR) this estimate measured. */
  frame: number;
  /** Seconds from the first frame of the recording (playback) or from the mode's start. */
  timeS: number;
  /** The filtered estimate, what the renderer uses (`DaylightFilter`): status, reason. */
  status: DaylightFilterStatus;
  reason: string;
  hasEstimate: boolean;
  /** E⊥sun and E⊥sky per channel (R, G, B), camera-linear units (c = 1). */
  sunIrradiance: Vec3;
  skyIrradiance: Vec3;
  /** ŝ, world frame (y up, x east, −z north turned by the world yaw), unit. */
  sunDirectionWorld: Vec3;
  /**
   * The lit and the shadow patches' mean radiance (camera-linear), the last estimate's that had
   * one (held while a frame has none; zeros before the first): the ground the planes' modelled
   * faces see.
   */
  groundRadianceLit: Vec3;
  groundRadianceShadow: Vec3;
  /** This frame's unfiltered estimator output. */
  raw: {
    status: EstimateStatus;
    reason: string;
    hasEstimate: boolean;
    sunIrradiance: Vec3;
    skyIrradiance: Vec3;
    sunToSkyRatio: Vec3;
    /** Where the absolute scale came from: Eq. 10 ('mean-albedo') or the picked ground ('ground-albedo'). */
    scaleSource: ScaleSource;
  };
  /** The recording's ground truth for that frame, where it has one (playback only). */
  groundTruth: { sunIrradiance: Vec3; skyIrradiance: Vec3 } | null;
}

export interface LumbraPageApi {
  readonly version: string;
  mode: AppModeKind;
  /** The frame on screen (playback: recording frame index), −1 before the first. */
  frame: number;
  /** Frames per second of the render loop. */
  fps: number;
  readonly estimate: LumbraEstimate;
  /** Fires `estimate` after each update of `estimate`. */
  readonly events: EventTarget;
  /** The message shown to the person ('' when none). */
  message(): string;
  play(): void;
  pause(): void;
  /** Playback: go to recording frame `index`. */
  seek(index: number): void;
  /** Sky lights of the rig, 1–128 (the slider). */
  setSkyLightCount(count: number): void;
  /**
   * The ground's albedo, [0.02, 1] (the Ground picker; GROUND_MATERIALS has the list): the
   * estimate's absolute scale then comes from the lit patches instead of Eq. 10. null: Eq. 10.
   */
  setGroundAlbedo(albedo: number | null): void;
  /** Draws (true) or hides (false) the object; its shadow stays either way. */
  setObjectDrawn(drawn: boolean): void;
  /** Removes (false) or restores (true) the object and its shadow. */
  setObjectPresent(present: boolean): void;
  /** Puts the object's foot at a world point on the ground. */
  placeObject(pointWorld: Vec3): void;
  /** Automatic pairs (app/src/auto/autoControl.ts): state, proposals, and the Auto/Accept buttons. */
  readonly auto: LumbraAutoApi;
  /** WebXR mode's state (app/src/xr/xrState.ts) while it runs, else null. */
  xr: LumbraXrState | null;
  /** Camera and XR modes: the next two taps are an upright object's foot and its shadow's tip. */
  startHeadingCalibration(): void;
  /** What the HUD's irradiance plot shows: its window, axis labels and the samples in it. */
  plot(): PlotView;
  /** The V label on each outlined patch (app/src/view/patchLabels.ts): its text and the V it shows. */
  patchLabels(): PatchLabelView[];
  /**
   * The shadow catcher's `casterAlbedo` (linear r, g, b): the placed object's area-weighted diffuse
   * albedo (app/src/view/objectAlbedo.ts), set when an object is placed; null when the term is off.
   */
  casterAlbedo(): Vec3 | null;
  /**
   * Overrides the catcher's `casterAlbedo` until the next object is placed: one number or r, g, b
   * in [0, 1] (else a RangeError), or null to take the bounce term out (the plain Eq. 15 catcher).
   */
  setCasterAlbedo(albedo: number | Vec3 | null): void;
  /**
   * The shadow catcher's `occluderIrradiance` (linear r, g, b, the estimate's irradiance units):
   * E_occ = π·Σ F_i·L_i, the known planes' light at the object's foot (src/estimate/
   * occluderIrradiance.ts; faces modelled with albedo 0.35 under the filtered estimate); null when
   * the term is off (no planes: camera mode, a recording without planes, AR before any is detected).
   */
  occluderIrradiance(): Vec3 | null;
  /**
   * The catcher's V*_s, its ground's sky visibility before the object: 1 − Σ F_i at the object's
   * foot while the planes' light is on (the sky their light replaces), else 1.
   */
  catcherSkyVisibilityBefore(): number;
  /** Switches the planes' light off (false: the plain Eq. 15 catcher) or back on (true, the default). */
  setOccluderLight(on: boolean): void;
  /** GPU objects alive (three.js `renderer.info`), for leak checks. */
  stats(): { geometries: number; textures: number; programs: number };
}

export function createEstimateSnapshot(): LumbraEstimate {
  return {
    count: 0,
    frame: -1,
    timeS: 0,
    status: 'waiting',
    reason: 'no estimate yet',
    hasEstimate: false,
    sunIrradiance: [0, 0, 0],
    skyIrradiance: [0, 0, 0],
    sunDirectionWorld: [0, 1, 0],
    groundRadianceLit: [0, 0, 0],
    groundRadianceShadow: [0, 0, 0],
    raw: {
      status: 'no-valid-pair',
      reason: '',
      hasEstimate: false,
      sunIrradiance: [0, 0, 0],
      skyIrradiance: [0, 0, 0],
      sunToSkyRatio: [0, 0, 0],
      scaleSource: 'mean-albedo',
    },
    groundTruth: null,
  };
}

function copy3(from: ArrayLike<number>, to: Vec3): void {
  to[0] = from[0]!;
  to[1] = from[1]!;
  to[2] = from[2]!;
}

const NO_RATIO: Readonly<Vec3> = [0, 0, 0];

/**
 * Writes one estimate of the pipeline into the snapshot in place (no allocation; ground truth
 * objects reused). `frame` is the measured frame's tag.
 */
export function updateEstimateSnapshot(
  snapshot: LumbraEstimate,
  event: EstimateEvent,
  timeS: number,
  truthFrame: RecordingFrame | null,
): void {
  const { filtered, sample } = event;
  snapshot.count++;
  snapshot.frame = event.tag;
  snapshot.timeS = timeS;
  snapshot.status = filtered.status;
  snapshot.reason = event.reason;
  snapshot.hasEstimate = filtered.hasEstimate;
  copy3(filtered.sunIrradiance, snapshot.sunIrradiance);
  copy3(filtered.skyIrradiance, snapshot.skyIrradiance);
  copy3(event.sunDirectionWorld, snapshot.sunDirectionWorld);
  if (event.estimate?.hasEstimate) {
    copy3(event.estimate.groundRadianceLit, snapshot.groundRadianceLit);
    copy3(event.estimate.groundRadianceShadow, snapshot.groundRadianceShadow);
  }
  const r = snapshot.raw;
  r.status = sample.status;
  r.reason = sample.reason;
  r.hasEstimate = sample.hasEstimate;
  copy3(sample.sunIrradiance, r.sunIrradiance);
  copy3(sample.skyIrradiance, r.skyIrradiance);
  copy3(event.estimate?.sunToSkyRatio ?? NO_RATIO, r.sunToSkyRatio);
  r.scaleSource = event.estimate?.scaleSource ?? 'mean-albedo';
  const sun = truthFrame?.ground_truth?.sun_irradiance;
  const sky = truthFrame?.ground_truth?.sky_irradiance;
  if (sun && sky) {
    snapshot.groundTruth ??= { sunIrradiance: [0, 0, 0], skyIrradiance: [0, 0, 0] };
    copy3(sun, snapshot.groundTruth.sunIrradiance);
    copy3(sky, snapshot.groundTruth.skyIrradiance);
  } else {
    snapshot.groundTruth = null;
  }
}

declare global {
  interface Window {
    lumbra?: LumbraPageApi;
    /** Set for the browser test harness (test/browser/harness.ts) once the page runs, or an error. */
    __pageReady?: boolean;
    __pageError?: string;
  }
}
