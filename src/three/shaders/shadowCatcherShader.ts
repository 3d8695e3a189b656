/**
 * The shadow catcher (Bertolini & Madsen 2020, Eq. 15) as data: on a mesh that stands for a real
 * surface, the camera pixel P* (decoded to linear light) times the ratio of the irradiance after
 * the augmentation to the irradiance before it:
 *
 *   P = P* · (σ*_s σ_s (n·ŝ) E⊥sun + V*_s V₀ S E⊥sky) / (σ*_s (n·ŝ) E⊥sun + V*_s V₀ E⊥sky),
 *   V₀ = (1 + cos tilt)/2, S = Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺
 *
 * σ_s, σ_i: the virtual objects' shadows; σ*_s, V*_s: the real surface's own sun and sky
 * visibility before the augmentation (uniforms). Two deliberate departures from the printed
 * Eq. 15, so that the catcher is exactly the identity where no virtual shadow falls:
 * - the "after" sky term is scaled by V*_s too (the printed numerator omits it, which would
 *   brighten real ground that walls already shade), treating real and virtual occluders as
 *   independent; the sun term likewise keeps σ*_s;
 * - "before" and "after" share one unoccluded sky, (1 + cos tilt)/2 (the estimator's V₀, 1 on
 *   level ground), the "after" one times the share Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺ the casters leave.
 *
 * With LUMBRA_SKY_VISIBILITY_MAP (a planar catcher) the sky share Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺
 * comes from a baked map (one look-up) instead of the loop over N lights.
 *
 * With LUMBRA_CASTER_BOUNCE (the catcher's `casterAlbedo` option) the "after" irradiance also
 * holds the light the virtual objects reflect onto the surface, on the share of the sky they hide
 * (casterBounceGlsl.ts); without it the shader is the one above, to the instruction.
 *
 * With LUMBRA_OCCLUDER_BOUNCE (the catcher's `occluderIrradiance` option) both irradiances also
 * hold E_occ, the light known real surfaces (a sunlit wall) reflect onto the surface
 * (src/estimate/occluderBounce.ts: π·Σ F_i·L_i): the augmentation hides little of a wall that
 * stands metres away, so that light reaches its shadow as it reaches the ground around it, and the
 * shadow is not darkened by it:
 *   P = P* · (… after … + E_occ) / (… before … + E_occ)
 */
import { CASTER_BOUNCE_PARS } from './casterBounceGlsl.js';
import { DAYLIGHT_LIGHTING_PARS } from './daylightLightingGlsl.js';
import { GROUND_BOUNCE_PARS } from './groundBounceGlsl.js';
import { SKY_MAP_WARP } from './skyVisibilityMapShader.js';
import { VIDEO_PARS } from './videoShader.js';

export const SHADOW_CATCHER_SHADER = Object.freeze({
  name: 'LumbraShadowCatcher',
  uniforms: {
    /** σ*_s: the real surface's sun visibility before the augmentation, [0, 1]. */
    lumbraSunVisibilityBefore: { value: 1 },
    /** V*_s: the real surface's sky visibility before the augmentation, [0, 1]. */
    lumbraSkyVisibilityBefore: { value: 1 },
  },
  vertexShader: /* glsl */ `
varying vec3 vLumbraPositionWorld;
varying vec3 vLumbraNormalWorld;
varying vec4 vLumbraClipPosition;
varying vec2 vLumbraPositionLocalXz;
void main() {
	vLumbraPositionLocalXz = position.xz;
	vec4 positionWorld = modelMatrix * vec4( position, 1.0 );
	vLumbraPositionWorld = positionWorld.xyz;
	// normalMatrix is for view space; back to world through the (orthogonal) view rotation.
	vLumbraNormalWorld = ( vec4( normalMatrix * normal, 0.0 ) * viewMatrix ).xyz;
	gl_Position = projectionMatrix * viewMatrix * positionWorld;
	vLumbraClipPosition = gl_Position;
}
`,
  fragmentShader: /* glsl */ `
varying vec3 vLumbraPositionWorld;
varying vec3 vLumbraNormalWorld;
varying vec4 vLumbraClipPosition;
varying vec2 vLumbraPositionLocalXz;
uniform float lumbraSunVisibilityBefore;
uniform float lumbraSkyVisibilityBefore;
${DAYLIGHT_LIGHTING_PARS}
${VIDEO_PARS}
#ifdef LUMBRA_SKY_VISIBILITY_MAP
	uniform sampler2D lumbraSkyVisibilityMap;
	uniform float lumbraSkyCosineSumBefore;
	${SKY_MAP_WARP}
#endif
#ifdef LUMBRA_OCCLUDER_BOUNCE
	uniform vec3 lumbraOccluderIrradiance; // E_occ, linear, the estimate's irradiance units
#endif
#ifdef LUMBRA_CASTER_BOUNCE
${GROUND_BOUNCE_PARS}
${CASTER_BOUNCE_PARS}
#endif
void main() {
	// The same screen uv as the video background's, so the pixel under the catcher is the same.
	vec2 screenUv = vLumbraClipPosition.xy / vLumbraClipPosition.w * 0.5 + 0.5;
	vec3 videoLinear = lumbraVideoLinear( screenUv ); // P*

	vec3 n = normalize( vLumbraNormalWorld ) * ( gl_FrontFacing ? 1.0 : - 1.0 );
	vec3 sunBefore = lumbraSunVisibilityBefore * max( dot( n, lumbraSunDirectionWorld ), 0.0 ) * lumbraSunIrradiance;
	// The catcher never casts, so it cannot shadow itself: no normal offset.
	vec3 sunAfter = sunBefore * lumbraSunVisibility( vLumbraPositionWorld, vec3( 0.0 ) );
	#ifdef LUMBRA_SKY_VISIBILITY_MAP
		vec2 skyShares = texture2D( lumbraSkyVisibilityMap, lumbraSkyMapUv( vLumbraPositionLocalXz ) ).rg;
		vec2 sky = vec2( skyShares.x, 1.0 ) * lumbraSkyCosineSumBefore;
		float geometricShare = skyShares.y;
	#else
		vec3 sums = lumbraSkyCosineSums3( vLumbraPositionWorld, n, vec3( 0.0 ), true );
		vec2 sky = sums.xy;
		float geometricShare = sums.y > 0.0 ? sums.z / sums.y : 1.0;
	#endif
	// Before: V*_s times the unoccluded sky of the tilt; after: times the share the casters leave.
	vec3 skyBefore = lumbraSkyVisibilityBefore * lumbraSkyIrradianceOn( n, vec2( 1.0 ) );
	vec3 before = sunBefore + skyBefore;
	vec3 after = sunAfter + lumbraSkyVisibilityBefore * lumbraSkyIrradianceOn( n, sky );
	vec3 shadeBefore = skyBefore; // the light of this ground where a sun shadow lies
	#ifdef LUMBRA_OCCLUDER_BOUNCE
		// The real surfaces' light, before and after alike (the augmentation hides little of it).
		before += lumbraOccluderIrradiance;
		after += lumbraOccluderIrradiance;
		shadeBefore += lumbraOccluderIrradiance;
	#endif
	#ifdef LUMBRA_CASTER_BOUNCE
		// F: the geometric share of the hemisphere the casters hide (not the sky's weighted one).
		float hidden = lumbraUnoccludedSkyVisibility( n ) * ( 1.0 - geometricShare );
		vec3 shadeShare = vec3(
			before.r > 0.0 ? shadeBefore.r / before.r : 1.0,
			before.g > 0.0 ? shadeBefore.g / before.g : 1.0,
			before.b > 0.0 ? shadeBefore.b / before.b : 1.0 );
		after += lumbraCasterBounce( vLumbraPositionWorld, n, hidden, videoLinear, shadeShare, lumbraSkyVisibilityBefore );
	#endif
	vec3 ratio = vec3( // Eq. 15; no light at all before: nothing to darken
		before.r > 0.0 ? after.r / before.r : 1.0,
		before.g > 0.0 ? after.g / before.g : 1.0,
		before.b > 0.0 ? after.b / before.b : 1.0 );

	gl_FragColor = vec4( videoLinear * ratio, 1.0 );
	#include <colorspace_fragment>
}
`,
});
