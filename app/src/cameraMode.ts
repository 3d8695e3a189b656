/**
 * Camera mode, for browsers without WebXR AR (iOS Safari, desktops): the camera through
 * getUserMedia, patches tapped on the image and followed by lumbra/gpu's template tracking, the
 * sun from the place (geolocation or the URL) and the time, the heading from the compass plus the
 * magnetic declination.
 *
 * There is no tracked pose here: the view assumes the phone 1.4 m above level ground, pitched
 * down by the device orientation's tilt (45° without one), with a nominal 65° horizontal field
 * of view. The estimate does not need the pose (level patches: n·ŝ is the sun's elevation alone);
 * only where the object stands and where its shadow falls does.
 *
 * Taps: the first two are a sunlit and a shadowed patch of the same material; the third places
 * the object; the next two add a pair; later ones move the object.
 */
import {
  magneticDeclination,
  solarPosition,
  sunDirectionWorld,
  trueHeadingDeg,
  watchHeading,
  worldYawDegFromForwardAzimuth,
  type CameraIntrinsics,
  type RecordingFrame,
  type SolarPosition,
  type Vec3,
} from '../../src/index.js';
import type { ImageSamplerPatch } from '../../src/gpu/index.js';
import type { AppContext, AppMode } from './appMode.js';
import { HeadingCalibration } from './headingCalibration.js';

export const CAMERA_HEIGHT_M = 1.4;
export const NOMINAL_HORIZONTAL_FOV_DEG = 65;
export const DEFAULT_PITCH_DOWN_DEG = 45;
/** Where to assume the phone is when neither the URL nor geolocation says (Copenhagen). */
export const FALLBACK_LOCATION = Object.freeze({ latitudeDeg: 55.6761, longitudeDeg: 12.5683 });
/** A tapped patch's radius, as a share of the frame's width (at least 5 px). */
export const TAP_RADIUS_SHARE = 0.035;
const SUN_REFRESH_MS = 1000;
const DEG = Math.PI / 180;

function geolocate(timeoutMs: number): Promise<{ latitudeDeg: number; longitudeDeg: number } | null> {
  if (!('geolocation' in navigator)) return Promise.resolve(null);
  return new Promise((resolve) => {
    navigator.geolocation.getCurrentPosition(
      (p) => resolve({ latitudeDeg: p.coords.latitude, longitudeDeg: p.coords.longitude }),
      () => resolve(null),
      { timeout: timeoutMs, maximumAge: 600_000 },
    );
  });
}

function discRegion(cx: number, cy: number, r: number, n = 16): number[] {
  const out: number[] = [];
  for (let k = 0; k < n; k++) out.push(cx + r * Math.cos((2 * Math.PI * k) / n), cy + r * Math.sin((2 * Math.PI * k) / n));
  return out;
}

/** The place: the URL's `lat`/`lon`, else geolocation (3 s at most), else the fallback. */
export async function placeFromParams(params: URLSearchParams): Promise<{ latitudeDeg: number; longitudeDeg: number }> {
  const lat = Number(params.get('lat'));
  const lon = Number(params.get('lon'));
  const given = params.has('lat') && params.has('lon') && Math.abs(lat) <= 90 && Math.abs(lon) <= 180 ? { latitudeDeg: lat, longitudeDeg: lon } : null;
  return given ?? (await geolocate(3000)) ?? FALLBACK_LOCATION;
}

/** The URL's `time` (UTC ms), or null: now. */
export function fixedTimeFromParams(params: URLSearchParams): number | null {
  const time = params.has('time') ? Date.parse(params.get('time')!) : Number.NaN;
  return Number.isFinite(time) ? time : null;
}

export class CameraMode implements AppMode {
  readonly kind = 'camera' as const;
  private readonly intrinsics: CameraIntrinsics;
  private readonly worldFromCamera = new Array<number>(16).fill(0);
  private readonly sun: Vec3 = [0, 1, 0];
  private readonly point: Vec3 = [0, 0, 0];
  private position: SolarPosition | undefined;
  private lastSunMs = -Infinity;
  private lastVideoTime = -1;
  private frameNumber = 0;
  private readonly startMs = performance.now();
  private worldYawDeg = 0;
  private pitchDownDeg = DEFAULT_PITCH_DOWN_DEG;
  private readonly taps: { u: number; v: number }[] = [];
  /** The heading calibration's next tap, or null; after one, the compass no longer sets the yaw. */
  private calibrating: 'foot' | 'tip' | null = null;
  private calibrated = false;
  private readonly calibration = new HeadingCalibration();
  private readonly stopHeading: () => void;
  private readonly onOrientation = (event: DeviceOrientationEvent): void => {
    // beta 90°: the phone upright, the camera level; beta 45°: looking 45° down.
    if (event.beta !== null && Number.isFinite(event.beta)) this.pitchDownDeg = Math.min(89, Math.max(0, 90 - event.beta));
  };

  private constructor(
    private readonly app: AppContext,
    private readonly video: HTMLVideoElement,
    private readonly stream: MediaStream,
    private readonly location: { latitudeDeg: number; longitudeDeg: number },
    private readonly fixedTimeMs: number | null,
  ) {
    const width = video.videoWidth;
    const height = video.videoHeight;
    const fx = width / 2 / Math.tan((NOMINAL_HORIZONTAL_FOV_DEG / 2) * DEG);
    this.intrinsics = { fx, fy: fx, cx: width / 2, cy: height / 2, width, height };
    app.estimator.setPatches([]);
    app.view.setPatchOutlines([]);
    app.view.setGroundPlane({ point: [0, 0, 0], normal: [0, 1, 0] });
    app.view.camera.setIntrinsics(this.intrinsics);
    this.updatePose();
    app.fitCanvas(width, height);
    app.view.placeObject([0, 0, -CAMERA_HEIGHT_M]);
    app.hud.setHint('Tap a sunlit patch of ground, then a shadowed patch of the same ground.');
    const declination = magneticDeclination({ ...location, timeMs: this.nowMs() }).declinationDeg;
    this.stopHeading = watchHeading(window, (reading) => {
      if (this.calibrated || reading.status !== 'ok' || reading.magneticHeadingDeg === undefined) return;
      this.worldYawDeg = worldYawDegFromForwardAzimuth(trueHeadingDeg(reading.magneticHeadingDeg, declination));
      this.lastSunMs = -Infinity;
    });
    window.addEventListener('deviceorientation', this.onOrientation);
  }

  /** Opens the camera (asks for permission) and the place. */
  static async open(app: AppContext, params: URLSearchParams): Promise<CameraMode> {
    if (!navigator.mediaDevices?.getUserMedia) throw new Error('this browser gives no camera access (getUserMedia); it needs https or localhost');
    const stream = await navigator.mediaDevices.getUserMedia({ audio: false, video: { facingMode: { ideal: 'environment' }, width: { ideal: 1280 }, height: { ideal: 720 } } });
    const video = document.createElement('video');
    video.muted = true;
    video.playsInline = true;
    video.hidden = true;
    video.srcObject = stream;
    document.body.append(video);
    await video.play();
    while (video.videoWidth === 0) await new Promise((r) => setTimeout(r, 20));
    return new CameraMode(app, video, stream, await placeFromParams(params), fixedTimeFromParams(params));
  }

  private nowMs(): number {
    return this.fixedTimeMs ?? Date.now();
  }

  private updatePose(): void {
    // Camera at (0, h, 0), yaw 0 (looking along −z), pitched down: R_x(−θ), column-major.
    const t = -this.pitchDownDeg * DEG;
    const m = this.worldFromCamera;
    m.fill(0);
    m[0] = 1;
    m[5] = Math.cos(t);
    m[6] = Math.sin(t);
    m[9] = -Math.sin(t);
    m[10] = Math.cos(t);
    m[13] = CAMERA_HEIGHT_M;
    m[15] = 1;
    this.app.view.camera.setWorldFromCamera(m);
  }

  private updateSun(wallMs: number): void {
    if (wallMs - this.lastSunMs < SUN_REFRESH_MS) return;
    this.lastSunMs = wallMs;
    this.position = solarPosition({ timeMs: this.nowMs(), ...this.location }, this.position);
    sunDirectionWorld(this.position.apparentZenithDeg, this.position.azimuthDeg, { worldYawDeg: this.worldYawDeg }, this.sun);
    this.app.view.rig.setSunDirectionWorld(this.sun[0], this.sun[1], this.sun[2]);
  }

  frame(nowMs: number): void {
    const video = this.video;
    this.updateSun(nowMs);
    this.updatePose();
    if (video.readyState < 2 || video.currentTime === this.lastVideoTime) return;
    this.lastVideoTime = video.currentTime;
    const { width, height } = this.intrinsics;
    if (video.videoWidth !== width || video.videoHeight !== height) return; // rotated: patches no longer fit
    this.app.view.setFrameImage(video);
    this.app.estimator.submit(video, width, height, null, this.sun, this.frameNumber, nowMs);
    this.app.renderer.resetState();
    this.app.api.frame = this.frameNumber++;
  }

  frameTimeS(): number {
    return (performance.now() - this.startMs) / 1000;
  }

  truthFrame(): RecordingFrame | null {
    return null;
  }

  frameLabel(): string {
    return `camera ${this.intrinsics.width}×${this.intrinsics.height} · ${this.location.latitudeDeg.toFixed(2)}°, ${this.location.longitudeDeg.toFixed(2)}°`;
  }

  /**
   * The next two taps: the foot of an upright object and the tip of its shadow, on the ground
   * under the assumed pose (level ground 1.4 m below, the device's tilt): the yaw from them is as
   * good as that pose, and it replaces the compass's.
   */
  startHeadingCalibration(): void {
    this.calibrating = 'foot';
    this.app.hud.setHint('Heading: tap the foot of an upright object standing in the sun.');
  }

  private calibrationTap(u: number, v: number): void {
    const { width, height } = this.intrinsics;
    const hit = this.app.view.groundPointAtPixel(u * width, v * height, width, height, this.point);
    if (!hit) return void this.app.hud.setHint('That is not on the ground: tap lower in the image.');
    if (this.calibrating === 'foot') {
      this.calibration.setFoot(hit);
      this.calibrating = 'tip';
      return void this.app.hud.setHint('Now tap the tip of its shadow.');
    }
    this.calibrating = null;
    this.position = solarPosition({ timeMs: this.nowMs(), ...this.location }, this.position);
    const result = this.calibration.finish(hit, this.position);
    if (result.status === 'ok') {
      this.worldYawDeg = result.worldYawDeg;
      this.calibrated = true;
      this.lastSunMs = -Infinity;
    }
    this.app.hud.setHint(result.status === 'ok' ? `Heading set from the shadow: ${result.reason}.` : `No heading: ${result.reason}.`);
  }

  tap(u: number, v: number): void {
    if (this.calibrating) return this.calibrationTap(u, v);
    const { width, height } = this.intrinsics;
    const n = this.taps.length;
    const placing = n === 2 || n >= 5;
    if (placing) {
      const hit = this.app.view.groundPointAtPixel(u * width, v * height, width, height, this.point);
      if (hit) this.app.view.placeObject(hit);
      if (n === 2) this.taps.push({ u, v });
      this.app.hud.setHint(n === 2 ? 'Tap two more patches for a second pair, or tap to move the object.' : '');
      return;
    }
    this.taps.push({ u, v });
    const pairTaps = this.taps.filter((_, i) => i !== 2);
    if (pairTaps.length % 2 === 1) {
      this.app.hud.setHint('Now tap a shadowed patch of the same ground.');
      return;
    }
    const r = Math.max(5, TAP_RADIUS_SHARE * width);
    const patches: ImageSamplerPatch[] = pairTaps.map((t, i) => ({
      id: `${i % 2 === 0 ? 'lit' : 'shadow'}-${(i >> 1) + 1}`,
      label: i % 2 === 0 ? 'lit' : 'shadow',
      pair: `pair-${(i >> 1) + 1}`,
      regionPx: discRegion(Math.min(width - r, Math.max(r, t.u * width)), Math.min(height - r, Math.max(r, t.v * height)), r),
      imageWidth: width,
      imageHeight: height,
    }));
    this.app.estimator.setPatches(patches);
    this.app.hud.setHint(this.taps.length === 2 ? 'Tap the ground to place the object.' : 'Tap to move the object.');
  }

  play(): void {
    void this.video.play();
  }

  pause(): void {
    this.video.pause();
  }

  seek(): void {}

  dispose(): void {
    this.stopHeading();
    window.removeEventListener('deviceorientation', this.onOrientation);
    for (const track of this.stream.getTracks()) track.stop();
    this.video.remove();
  }
}
