/**
 * lumbra's core: solar position, radiometry, the estimator and the recording format. Runs in
 * Node and in the browser; imports neither three.js nor any Node built-in (those live in
 * `lumbra/node`, `lumbra/three` and `lumbra/gpu`).
 *
 * Every name here is exported on purpose and recorded in etc/api/lumbra.api.md (`npm run api`
 * updates it, `npm run lint` fails when this surface changes without it). The NREL SPA's
 * intermediate steps are in `lumbra/solar/steps`. Building blocks (vector helpers, the zip
 * reader's parts, the estimator's fusion steps, error-message helpers) are internal: the repository's
 * own tests, benchmarks and app import them from their modules by path.
 */

// Solar position (NREL SPA, Reda & Andreas 2004) and the sun's direction.
export {
  DEFAULT_ELEVATION_M,
  DEFAULT_PRESSURE_MBAR,
  DEFAULT_TEMPERATURE_C,
  SPA_MAX_TIME_MS,
  SPA_MIN_TIME_MS,
  solarPosition,
  solarPositionBatch,
  sunriseTransitSunset,
  type SolarPosition,
  type SolarPositionBatchInput,
  type SolarPositionBatchOutput,
  type SolarPositionInput,
  type SunEventsStatus,
  type SunTransit,
  type SunriseTransitSunset,
  type SunriseTransitSunsetInput,
} from './solar/solarPosition.js';
export { DEFAULT_ATMOSPHERIC_REFRACTION_DEG } from './solar/spa.js';
export { DEFAULT_UT1_MINUS_UTC_SECONDS, deltaTSecondsAt } from './solar/deltaT.js';
export {
  sunDirectionEnu,
  sunDirectionWorld,
  worldYawDegFromForwardAzimuth,
  zenithAzimuthFromWorld,
  type DirectionTarget,
  type DirectionTuple,
  type WorldYawOptions,
  type ZenithAzimuthDeg,
} from './solar/sunDirection.js';

// Heading: compass, magnetic declination (WMM), the sun's shadow.
export {
  headingFromOrientationEvent,
  trueHeadingDeg,
  watchHeading,
  type HeadingAxis,
  type HeadingReading,
  type HeadingSource,
  type HeadingStatus,
  type OrientationEventLike,
  type OrientationEventTargetLike,
  type WatchHeadingOptions,
} from './solar/heading.js';
export {
  magneticDeclination,
  type MagneticDeclination,
  type MagneticDeclinationInput,
} from './solar/magneticDeclination.js';
export {
  DEFAULT_TAP_ERROR_M,
  worldYawFromShadow,
  type ShadowHeading,
  type ShadowHeadingInput,
  type ShadowHeadingStatus,
} from './solar/shadowHeading.js';

// Radiometry: sRGB, images, luminance, robust patch statistics.
export type { Vec3 } from './math/vec3.js';
export type { Rgb } from './radiometry/rgb.js';
export { SRGB8_TO_LINEAR, linearToSrgb, srgbToLinear } from './radiometry/srgb.js';
export { linearImageFromLinear16, linearImageFromSrgb8, type LinearImage } from './radiometry/linearImage.js';
export { LUMINANCE_WEIGHTS, meanRelativeLuminance, relativeLuminance } from './radiometry/luminance.js';
export { LINEAR16_QUANTISATION, SRGB8_QUANTISATION, type Quantisation } from './radiometry/quantisation.js';
export {
  DEFAULT_ROBUST_CLIP_SIGMAS,
  patchStatistics,
  rectPixelIndices,
  type PatchStatistics,
  type PatchStatisticsOptions,
  type PixelRect,
} from './radiometry/patchStatistics.js';

// The estimator (Bertolini & Madsen 2020): one frame's estimate, the paper's equations, the filter.
export {
  estimateDaylight,
  type DaylightEstimate,
  type EstimateInput,
  type PairResult,
  type ScaleSource,
} from './estimate/estimateDaylight.js';
export {
  GROUND_ALBEDO_RANGE,
  GROUND_MATERIALS,
  isGroundMaterial,
  parseGroundAlbedo,
  type GroundMaterial,
  type GroundMaterialAlbedo,
} from './estimate/groundAlbedo.js';
export { statusHasEstimate, type EstimateStatus, type PairStatus } from './estimate/status.js';
export {
  DEFAULT_PAIR_THRESHOLDS,
  type PairAssessment,
  type PairInput,
  type PairThresholds,
} from './estimate/pairAssessment.js';
export { measurementFromStatistics, type PatchMeasurement } from './estimate/patchMeasurement.js';
export {
  DEFAULT_MATERIAL_MISMATCH,
  DEFAULT_SUN_DIRECTION_SIGMA_DEG,
  sunToSkyRatio,
  type RatioInputs,
  type RatioResult,
} from './estimate/sunSkyRatio.js';
export { solveIrradiance, type IrradianceSolution } from './estimate/irradianceSolution.js';
export { DEFAULT_MEAN_ALBEDO, whiteBalanceConstant } from './estimate/whiteBalance.js';
export {
  DEFAULT_DAYLIGHT_FILTER_OPTIONS,
  DaylightFilter,
  type DaylightFilterOptions,
  type DaylightFilterStatus,
  type HeldExposure,
  type DaylightSample,
  type FilteredDaylight,
} from './estimate/daylightFilter.js';

// Cameras and the projection of a patch into a frame.
export {
  cameraOfRecording,
  cameraPositionWorld,
  type CameraIntrinsics,
  type PinholeCamera,
} from './geometry/camera.js';
export { rigidTransformProblem } from './geometry/rigidTransform.js';
export {
  DEFAULT_DISC_VERTEX_COUNT,
  DEFAULT_MIN_PIXEL_COUNT,
  DEFAULT_NEAR_PLANE_M,
  patchPolygonWorld,
  projectPatch,
  projectShape,
  type PatchProjection,
  type PixelPoint,
  type ProjectPatchOptions,
  type ProjectionStatus,
} from './recording/projection.js';

// The recording format: manifest, validation, the sun of a frame, patch samples.
export {
  RECORDING_FORMAT,
  RECORDING_FORMAT_VERSION,
  RECORDING_FORMAT_VERSIONS,
  RECORDING_MANIFEST_FILE,
  frameTimeMs,
  parseUtcTimeMs,
  recordingIsDirectLightOnly,
  stringifyRecording,
  type DiscShape,
  type GroundPlane,
  type GroundTruthLeaf,
  type PatchLabel,
  type PatchShape,
  type QuadShape,
  type RecordingApp,
  type RecordingCamera,
  type RecordingCompass,
  type RecordingFormatVersion,
  type RecordingFrame,
  type RecordingGps,
  type RecordingGroundTruth,
  type RecordingImagePatch,
  type RecordingLocation,
  type RecordingManifest,
  type RecordingPatch,
  type RecordingPlane,
  type RecordingVideo,
} from './recording/manifest.js';
export {
  formatRecordingErrors,
  parseRecordingJson,
  validateRecording,
  type RecordingError,
  type RecordingValidation,
} from './recording/validate.js';
export { frameSunDirectionWorld, recordingSunDirectionWorld } from './recording/frameSun.js';
export {
  DEFAULT_SKY_VISIBILITY,
  defaultSkyVisibility,
  pairMeasurements,
  samplePatches,
  type PairMeasurement,
  type PairSample,
  type PairSampleStatus,
  type PatchMeanMeasurement,
  type PatchSample,
  type PatchSampleStatus,
  type SamplePatchesOptions,
} from './recording/patchSamples.js';

// Sky visibility: a tilted patch's unoccluded sky, and the sky that planar occluders block.
export { unoccludedSkyVisibility } from './geometry/unoccludedSkyVisibility.js';
export {
  skyVisibilityFromPlanes,
  type OccluderPolygon,
  type OccluderSkipReason,
  type PlaneSkyVisibility,
  type PlaneSkyVisibilityStatus,
} from './geometry/planeSkyVisibility.js';
export {
  patchSkyVisibility,
  patchSkyVisibilityFromPlanes,
  type PatchSkyVisibility,
  type SkyVisibilitySource,
} from './recording/patchSkyVisibility.js';

// The light known real surfaces (planes) reflect onto the patches: form factors per plane, the
// faces' radiance measured in the frame or modelled, and the estimate with that light taken off.
export {
  DEFAULT_SPLIT_GRID,
  occluderFormFactors,
  type OccluderFormFactor,
  type OccluderFormFactors,
} from './geometry/occluderFormFactors.js';
export { firstHitPolygonMap, planeFacePixels } from './geometry/planeFacePixels.js';
export {
  DEFAULT_SURFACE_ALBEDO,
  modelledSurfaceRadiance,
  seenSurfaceRadiance,
  type OccluderRadiance,
  type SeenSurface,
  type SurfaceLight,
} from './estimate/occluderBounce.js';
export {
  OCCLUDER_POINT_CHANGE_M,
  OccluderIrradianceAt,
  occluderIrradiance,
  type MeasuredFaceRadiance,
} from './estimate/occluderIrradiance.js';
export {
  estimateDaylightWithSurfaces,
  type PairSurfaces,
  type PatchSurface,
  type SurfaceBounceEstimate,
  type SurfaceBounceOptions,
} from './estimate/occluderBounceEstimate.js';
export {
  frameFaceRadiance,
  manifestPolygons,
  pairSurfacesOfFrame,
  patchSurfaceFormFactors,
  patchSurfaces,
  type FaceRadiance,
  type PatchSurfacesOptions,
} from './recording/patchSurfaces.js';

// Automatic lit/shadow pairs: proposals from one image, and their measurement for the estimator.
export {
  DEFAULT_PROPOSE_PAIRS_OPTIONS,
  type AnalysisGeometry,
  type ConfidenceReason,
  type GroundView,
  type PairProposal,
  type PairProposals,
  type ProposalStatus,
  type ProposedRegion,
  type ProposePairsInput,
  type ProposePairsOptions,
} from './pairs/proposal.js';
export { proposePairs } from './pairs/proposePairs.js';
export {
  proposalPairInput,
  proposalsPairInputs,
  proposalsTextureVariances,
  regionFullResolutionIndices,
  type PairInputOptions,
} from './pairs/pairInputs.js';
export {
  correlatedTextureVariance,
  textureScalingExponent,
  WHITE_TEXTURE_EXPONENT,
} from './estimate/textureVariance.js';
export { blockVarianceProfile, type BlockVarianceProfile } from './radiometry/blockVariance.js';
export { regionSkyVisibility, type RegionSkyVisibility } from './pairs/regionSkyVisibility.js';
