/**
 * The recording manifest (`recording.json`) as TypeScript types. They mirror
 * `recording.schema.json` field for field and keep its snake_case names, because a manifest is
 * JSON that people write by hand and other tools read; `docs/recording-format.md` describes each
 * field with its unit and frame.
 *
 * Frames (docs/design.md): world is three.js's, y up, right-handed, metres; with `world_yaw_deg` = 0,
 * x is east and −z is true north. Camera: x right, y up, looking down −z. Pixels: (0, 0) is the
 * top-left corner of the top-left pixel, u right, v down; pixel (i, j) has its centre at
 * (i + 0.5, j + 0.5).
 */
import type { CameraIntrinsics } from '../geometry/camera.js';
import type { Vec3 } from '../math/vec3.js';

export type { CameraIntrinsics };
import type { Rgb } from '../radiometry/rgb.js';

/**
 * The newest `version` this code reads and writes. Version 2 is version 1 plus image patches
 * (`image_patches`, `frames[].patch_offsets_px`); version 3 is version 2 plus `planes`. Each is
 * valid as the next with its version changed, and writers write the lowest version whose fields
 * they use.
 */
export const RECORDING_FORMAT_VERSION = 3;
/** Every `version` this code reads. */
export const RECORDING_FORMAT_VERSIONS: readonly RecordingFormatVersion[] = Object.freeze([1, 2, 3]);
export type RecordingFormatVersion = 1 | 2 | 3;
/** The `format` tag of every recording manifest. */
export const RECORDING_FORMAT = 'lumbra-recording';
/** The manifest's file name inside a recording folder. */
export const RECORDING_MANIFEST_FILE = 'recording.json';

/** The app that recorded the session; extra fields are strings, numbers or booleans. */
export interface RecordingApp {
  name: string;
  version?: string;
  device?: string;
  [field: string]: string | number | boolean | undefined;
}

/** The site, for the sun position (SPA inputs). */
export interface RecordingLocation {
  /** Degrees north, WGS 84. */
  latitude_deg: number;
  /** Degrees east, WGS 84. */
  longitude_deg: number;
  /** Metres above mean sea level. */
  elevation_m: number;
  /** Mean air pressure, millibars; readers default to 1013.25. */
  pressure_mbar?: number;
  /** Mean air temperature, °C; readers default to 15. */
  temperature_c?: number;
}

/** The ground plane, world coordinates; `normal` points to the sky side (positive y). */
export interface GroundPlane {
  point: Vec3;
  normal: Vec3;
}

/** A disc on a plane, world coordinates. `normal` need not be unit length. */
export interface DiscShape {
  type: 'disc';
  center: Vec3;
  normal: Vec3;
  radius_m: number;
}

/** A convex quadrilateral on a plane: four corners in order around it, world coordinates. */
export interface QuadShape {
  type: 'quad';
  corners: [Vec3, Vec3, Vec3, Vec3];
}

export type PatchShape = DiscShape | QuadShape;

/** lit: in direct sun; shadow: the same material shaded from the sun. */
export type PatchLabel = 'lit' | 'shadow';

export interface RecordingPatch {
  /** Unique among the manifest's patches. */
  id: string;
  label: PatchLabel;
  /** The pair id; a pair has exactly one lit and one shadow patch. */
  pair: string;
  /**
   * V_s, the visible fraction of the sky dome, in [0, 1]; readers default to V from `planes`
   * (version 3), else (1 + cos t)/2 for the normal's tilt t (1 on level ground).
   */
  sky_visibility?: number;
  shape: PatchShape;
}

/**
 * An image patch (version 2): a region drawn on the frames, in pixels, for sessions without a
 * tracked pose (the app's camera mode). It lies on the ground plane: its outward normal is
 * `ground_plane.normal`. In frame i it covers `outline_px` moved by that frame's
 * `patch_offsets_px[id]` (where the app's tracker found it), or `outline_px` as it is when the
 * frame gives no offsets.
 */
export interface RecordingImagePatch {
  id: string;
  label: PatchLabel;
  pair: string;
  sky_visibility?: number;
  /** 3–64 points [u, v], pixels from the frame's top-left corner, in order around a convex outline. */
  outline_px: [number, number][];
}

/**
 * A planar occluder (version 3): a wall, a canopy, a table top, as WebXR plane detection reports
 * it or a generator knows it. Readers compute each world patch's sky visibility from them.
 */
export interface RecordingPlane {
  /** Unique among the planes. */
  id: string;
  /** 3–64 points [x, y, z], world metres, in order around a planar outline (either winding). */
  polygon: Vec3[];
  /** As WebXR's XRPlane.orientation says it; informative. */
  orientation?: 'horizontal' | 'vertical';
  /** What found it, free text (e.g. "webxr-plane-detection", "generator"). */
  source?: string;
}

/** The video that holds the frames, when they are not image files. */
export interface RecordingVideo {
  /** Relative path inside the recording folder. */
  file: string;
  mime_type?: string;
}

/** The recording format's camera: `PinholeCamera` (src/geometry/camera.ts) under its JSON names. */
export interface RecordingCamera {
  /**
   * Camera-to-world 4×4 matrix, 16 numbers, column-major (three.js `Matrix4.elements`): elements
   * 12, 13, 14 are the camera's position in metres. Rigid: orthonormal rotation, bottom row 0 0 0 1.
   */
  world_from_camera: number[];
  intrinsics: CameraIntrinsics;
}

/** A GPS fix, WGS 84. */
export interface RecordingGps {
  latitude_deg: number;
  longitude_deg: number;
  altitude_m?: number;
  /** Horizontal accuracy, metres. */
  accuracy_m?: number;
}

/** The compass heading of the camera's viewing direction, degrees clockwise from magnetic north. */
export interface RecordingCompass {
  magnetic_heading_deg: number;
  accuracy_deg?: number;
}

/** Leaf values allowed inside `ground_truth`. */
export type GroundTruthLeaf = number | string | boolean | null | number[];

/**
 * What a renderer or a measurement says the estimator should find, in the frame's camera-linear
 * units: `sun_irradiance` is E⊥_sun, `sky_irradiance` is E⊥_sky (docs/design.md).
 */
export interface RecordingGroundTruth {
  sun_irradiance?: Rgb;
  sky_irradiance?: Rgb;
  [field: string]: GroundTruthLeaf | { [field: string]: GroundTruthLeaf } | undefined;
}

export interface RecordingFrame {
  /** UTC: ISO 8601 ending in Z, or milliseconds since 1970-01-01T00:00:00Z. */
  time_utc: string | number;
  /** Image file relative to the recording folder (image recordings). */
  image?: string;
  /** Seconds from the start of `video` (video recordings). */
  video_time_s?: number;
  camera: RecordingCamera;
  gps?: RecordingGps;
  compass?: RecordingCompass;
  /** From the ground toward the sun, world coordinates (ground-truth generators know it). */
  sun_direction_world?: Vec3;
  ground_truth?: RecordingGroundTruth;
  /**
   * Version 2: per image patch id, how far its outline had moved in this frame, [du, dv] pixels,
   * or null when it was not found in this frame (not yet tapped, or the tracker lost it). An
   * image patch without an entry in a frame that has this field is not measured in that frame.
   */
  patch_offsets_px?: Record<string, [number, number] | null>;
}

export interface RecordingManifest {
  $schema?: string;
  format: typeof RECORDING_FORMAT;
  version: RecordingFormatVersion;
  description?: string;
  app?: RecordingApp;
  location: RecordingLocation;
  /** Degrees: the rotation about +y that takes true north to the world's −z (0: −z is north). */
  world_yaw_deg: number;
  ground_plane: GroundPlane;
  /** World patches (2–64 in version 1; in version 2, 0–64 with `image_patches` making up the rest). */
  patches: RecordingPatch[];
  /** Version 2: image patches (camera mode). */
  image_patches?: RecordingImagePatch[];
  /** Version 3: planar occluders, for the patches' sky visibility. */
  planes?: RecordingPlane[];
  video?: RecordingVideo;
  frames: RecordingFrame[];
}

const ISO_UTC = /^(\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2})(\.\d{1,9})?Z$/;

/**
 * Milliseconds since the Unix epoch of a `time_utc` value: a number is taken as it is; a string
 * must be ISO 8601 with a Z suffix and a real calendar date and time (no 24:00, no leap second,
 * no 30 February — which `Date.parse` would quietly roll over into March). NaN otherwise.
 */
export function parseUtcTimeMs(timeUtc: string | number): number {
  if (typeof timeUtc === 'number') return Number.isFinite(timeUtc) ? timeUtc : NaN;
  const m = ISO_UTC.exec(timeUtc);
  if (m === null) return NaN;
  const [year, month, day, hour, minute, second] = m.slice(1, 7).map(Number) as [
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const daysInMonth =
    new Date(Date.UTC(2000, month, 0)).getUTCDate() - (month === 2 && !isLeapYear(year) ? 1 : 0);
  if (month < 1 || month > 12 || day < 1 || day > daysInMonth || hour > 23 || minute > 59 || second > 59)
    return NaN;
  const fractionMs = m[7] === undefined ? 0 : Number(m[7]) * 1000;
  const date = new Date(0);
  date.setUTCFullYear(year, month - 1, day); // not Date.UTC: it maps years 0–99 to 1900–1999
  date.setUTCHours(hour, minute, second, 0);
  return date.getTime() + fractionMs;
}

function isLeapYear(year: number): boolean {
  return (year % 4 === 0 && year % 100 !== 0) || year % 400 === 0;
}

/** The instant of a frame, milliseconds since the Unix epoch (NaN for a malformed time). */
export function frameTimeMs(frame: Pick<RecordingFrame, 'time_utc'>): number {
  return parseUtcTimeMs(frame.time_utc);
}

/**
 * The manifest as text, the way `writeRecording` stores it: JSON with two-space indents, arrays of
 * numbers (vectors, matrices, colours) on one line so that a person can read a pose, and a final
 * newline. Fields that are undefined are left out, as JSON.stringify does.
 */
export function stringifyRecording(manifest: RecordingManifest): string {
  return `${formatJson(manifest, '')}\n`;
}

function formatJson(value: unknown, indent: string): string {
  if (Array.isArray(value)) {
    if (value.every((v) => v === null || typeof v !== 'object'))
      return `[${value.map((v) => JSON.stringify(v) ?? 'null').join(', ')}]`;
    const inner = indent + '  ';
    return `[\n${value.map((v) => inner + formatJson(v, inner)).join(',\n')}\n${indent}]`;
  }
  if (typeof value === 'object' && value !== null) {
    const inner = indent + '  ';
    const entries = Object.entries(value).filter(([, v]) => v !== undefined && typeof v !== 'function');
    if (entries.length === 0) return '{}';
    return `{\n${entries.map(([k, v]) => `${inner}${JSON.stringify(k)}: ${formatJson(v, inner)}`).join(',\n')}\n${indent}}`;
  }
  return JSON.stringify(value) ?? 'null';
}

/**
 * Whether the recording says its frames hold direct light only (`app.light_transport` is
 * "direct": a generator's renders without interreflection, as the bundled sample's). Light that
 * real surfaces reflect (src/estimate/occluderBounce.ts) is then not in its pixels.
 */
export function recordingIsDirectLightOnly(manifest: Pick<RecordingManifest, 'app'>): boolean {
  return manifest.app?.['light_transport'] === 'direct';
}
