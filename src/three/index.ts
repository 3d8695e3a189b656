/**
 * lumbra/three: render augmentations with the estimated daylight (Bertolini & Madsen 2020,
 * Sec. 3.3): the DaylightRig (sun + N shadowed sky lights, Eq. 14, and optionally the ground's
 * bounce light), materials extended to use it, the video background, the shadow catcher (Eq. 15)
 * and the DaylightEnvironment (the estimate as a prefiltered environment map, for specular). three.js is a peer dependency; only this
 * entry point imports it.
 */
export type { DaylightInput } from './daylightInput.js';
export {
  DaylightRig,
  DEFAULT_DAYLIGHT_RIG_OPTIONS,
  type DaylightRigOptions,
  type SkyModel,
  type SkyShadowDependent,
} from './daylightRig.js';
export {
  DaylightEnvironment,
  DEFAULT_DAYLIGHT_ENVIRONMENT_OPTIONS,
  type DaylightEnvironmentOptions,
} from './daylightEnvironment.js';
export type { SkyMapUniforms, SkyVisibilityMap } from './skyVisibilityMap.js';
export type { DaylightUniforms } from './daylightUniforms.js';
export {
  skyLightDirections,
  skyCosineWeight,
  GOLDEN_ANGLE_RAD,
  MAX_SKY_LIGHTS,
} from './skyLightDirections.js';
export {
  augmentMaterial,
  augmentObject,
  augmentingRig,
  isAugmentable,
  removeAugment,
} from './augmentMaterial.js';
export {
  VideoBackground,
  markSrgb,
  VIDEO_BACKGROUND_RENDER_ORDER,
  type VideoBackgroundOptions,
  type VideoDecode,
  type VideoUniforms,
} from './videoBackground.js';
export { ShadowCatcher, DEFAULT_SHADOW_CATCHER_SIZE, type ShadowCatcherOptions } from './shadowCatcher.js';
export { AUGMENT_SHADER, type ShaderExtension } from './shaders/augmentShader.js';
export { SHADOW_CATCHER_SHADER } from './shaders/shadowCatcherShader.js';
export { VIDEO_BACKGROUND_SHADER } from './shaders/videoShader.js';
export {
  ENVIRONMENT_BASIS_SHADER,
  ENVIRONMENT_COMPOSE_SHADER,
  type CubePassShader,
} from './shaders/environmentShader.js';
export { GROUND_BOUNCE_SAMPLE_COUNT } from './shaders/groundBounceGlsl.js';
export { CASTER_BOUNCE_SAMPLE_COUNT } from './shaders/casterBounceGlsl.js';
export { shadowRightWorld } from './shadowFrame.js';
