/**
 * GLSL shared by the augment material and the shadow catcher: the rig's uniforms, the sky's
 * shadowed cosine sums over N lights (Eq. 14, 15) and the sun's soft shadow.
 *
 * Frames: world, y up; `…World` names say so. Units: irradiance in camera-linear units.
 * The map conventions (uv, depth, right vector) are those of src/three/shadowFrame.ts.
 *
 * References
 * - src/geometry/unoccludedSkyVisibility.ts: V₀ = (1 + cos t)/2, shared with the estimator.
 * - Bertolini & Madsen 2020, Sec. 3.3, Eq. 14 and 15.
 * - Fernando 2005, "Percentage-closer soft shadows" (the sun's penumbra).
 * - Jimenez 2014, "Next generation post processing in Call of Duty: AW" (interleaved gradient
 *   noise, to rotate the sample disc per pixel).
 */
import { UNOCCLUDED_SKY_VISIBILITY_GLSL } from '../../geometry/unoccludedSkyVisibility.js';

/** Most sky lights a shader loops over; the count itself is a uniform, so N changes without a recompile. */
export const GLSL_MAX_SKY_LIGHTS = 256;

/** A shadow map's x axis for light direction l: mirrors shadowRightWorld() in shadowFrame.ts. */
export const SHADOW_RIGHT_GLSL = /* glsl */ `
vec3 lumbraShadowRight( vec3 l ) {
	return normalize( abs( l.y ) < 0.999 ? vec3( l.z, 0.0, - l.x ) : vec3( 0.0, - l.z, l.y ) );
}
`;

/** Uniform declarations and functions; insert before `void main()`. */
export const DAYLIGHT_LIGHTING_PARS = /* glsl */ `
#define LUMBRA_MAX_SKY_LIGHTS ${GLSL_MAX_SKY_LIGHTS}

uniform vec3 lumbraSunIrradiance;          // E⊥sun, zero when the sun is below the horizon
uniform vec3 lumbraSunDirectionWorld;      // ŝ, unit, toward the sun
uniform highp sampler2D lumbraSunShadowDepth;
uniform vec3 lumbraSunShadowDirectionWorld; // the ŝ the sun map was rendered for
uniform vec4 lumbraSunShadowSphere;        // the map's caster sphere: centre, radius (0: no casters)
uniform float lumbraSunAngularRadiusTan;   // tan of the sun's angular radius (0.265°)

uniform vec3 lumbraSkyIrradiancePerLight;  // E⊥sky / W (Eq. 14)
uniform vec3 lumbraSkyIrradiance;          // E⊥sky
uniform int lumbraSkyLightCount;           // N
uniform highp sampler2D lumbraSkyFrames;   // per tile: (l.xyz, R), (c.xyz, w)
uniform highp sampler2DShadow lumbraSkyAtlas;
uniform vec2 lumbraSkyAtlasGrid;           // tiles per row, rows
uniform float lumbraSkyTileSizePx;

${SHADOW_RIGHT_GLSL}

// σ_i for sky tile i: 1 lit, 0 shadowed, bilinear PCF in between.
float lumbraSkyTileVisibility( int i, vec3 l, float radius, vec3 centre, vec3 positionWorld ) {
	vec3 right = lumbraShadowRight( l );
	vec3 up = cross( l, right );
	vec3 d = positionWorld - centre;
	vec2 uv = vec2( dot( d, right ), dot( d, up ) ) / ( 2.0 * radius ) + 0.5;
	// Outside the tile the ray toward light i misses every caster.
	if ( uv.x <= 0.0 || uv.y <= 0.0 || uv.x >= 1.0 || uv.y >= 1.0 ) return 1.0;
	float texel = 1.0 / lumbraSkyTileSizePx;
	float depth = ( radius - dot( d, l ) ) / ( 2.0 * radius ) - 0.5 * texel;
	uv = clamp( uv, vec2( 0.5 * texel ), vec2( 1.0 - 0.5 * texel ) ); // no bleeding into the next tile
	vec2 tile = vec2( mod( float( i ), lumbraSkyAtlasGrid.x ), floor( float( i ) / lumbraSkyAtlasGrid.x ) );
	return texture( lumbraSkyAtlas, vec3( ( tile + uv ) / lumbraSkyAtlasGrid, min( depth, 1.0 ) ) );
}

// x: Σ w_i σ_i (n·l_i)⁺, y: Σ (n·l_i)⁺ over the sky lights; times E⊥sky / W they are the sky's
// irradiance with and without the casters (Eq. 14, 15; w_i = 1 for the uniform sky, else the
// rig's skyModel weights, normalised so that level ground still gets E⊥sky).
// faceNormalWorld offsets the lookup by one shadow-map texel against acne.
// The same sums and, z, the unweighted Σ σ_i (n·l_i)⁺: the geometric share the casters leave,
// whatever the sky's radiance (the catcher's caster bounce needs the hidden solid angle).
vec3 lumbraSkyCosineSums3( vec3 positionWorld, vec3 normalWorld, vec3 faceNormalWorld, bool shadowed ) {
	vec3 sums = vec3( 0.0 );
	for ( int i = 0; i < LUMBRA_MAX_SKY_LIGHTS; i ++ ) {
		if ( i >= lumbraSkyLightCount ) break;
		vec4 lightAndRadius = texelFetch( lumbraSkyFrames, ivec2( i, 0 ), 0 );
		float cosine = dot( normalWorld, lightAndRadius.xyz );
		if ( cosine <= 0.0 ) continue;
		vec4 centreAndWeight = texelFetch( lumbraSkyFrames, ivec2( i, 1 ), 0 );
		float visibility = 1.0;
		if ( shadowed && lightAndRadius.w > 0.0 ) {
			float texelWorld = 2.0 * lightAndRadius.w / lumbraSkyTileSizePx;
			visibility = lumbraSkyTileVisibility( i, lightAndRadius.xyz, lightAndRadius.w, centreAndWeight.xyz, positionWorld + faceNormalWorld * texelWorld );
		}
		// w_i: the light's share of the sky's radiance (1: the uniform sky of Eq. 14).
		sums += vec3( centreAndWeight.w * cosine * visibility, cosine, cosine * visibility );
	}
	return sums;
}

vec2 lumbraSkyCosineSums( vec3 positionWorld, vec3 normalWorld, vec3 faceNormalWorld, bool shadowed ) {
	return lumbraSkyCosineSums3( positionWorld, normalWorld, faceNormalWorld, shadowed ).xy;
}

${UNOCCLUDED_SKY_VISIBILITY_GLSL}
// The sky's irradiance on a surface of normal n from its cosine sums: the unoccluded sky of its
// tilt, (1 + cos t)/2 — the estimator's V₀, the same function — times the share the casters
// leave, Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺. On level ground this is Σ σ_i (n·l_i) E⊥sky / W (Eq. 14)
// exactly; on a slope it replaces the lights' discrete Σ (n·l_i)⁺/W by the exact V₀.
vec3 lumbraSkyIrradianceOn( vec3 normalWorld, vec2 cosineSums ) {
	float share = cosineSums.y > 0.0 ? cosineSums.x / cosineSums.y : 1.0;
	return lumbraUnoccludedSkyVisibility( normalWorld ) * share * lumbraSkyIrradiance;
}

float lumbraInterleavedGradientNoise( vec2 pixel ) {
	return fract( 52.9829189 * fract( dot( pixel, vec2( 0.06711056, 0.00583715 ) ) ) );
}

// k-th of n points of a Vogel (golden-angle) disc of radius 1, turned by angle.
vec2 lumbraVogelDisc( int k, int n, float angle ) {
	float r = sqrt( ( float( k ) + 0.5 ) / float( n ) );
	float theta = float( k ) * 2.39996323 + angle;
	return r * vec2( cos( theta ), sin( theta ) );
}

// σ_s: the sun's visibility, soft with the sun's angular size.
float lumbraSunVisibility( vec3 positionWorld, vec3 faceNormalWorld ) {
	float radius = lumbraSunShadowSphere.w;
	if ( radius <= 0.0 ) return 1.0;
	vec3 s = lumbraSunShadowDirectionWorld;
	vec3 right = lumbraShadowRight( s );
	vec3 up = cross( s, right );
	float texel = 1.0 / float( textureSize( lumbraSunShadowDepth, 0 ).x );
	vec3 d = positionWorld + faceNormalWorld * ( 1.5 * 2.0 * radius * texel ) - lumbraSunShadowSphere.xyz;
	vec2 uv = vec2( dot( d, right ), dot( d, up ) ) / ( 2.0 * radius ) + 0.5;
	if ( uv.x <= 0.0 || uv.y <= 0.0 || uv.x >= 1.0 || uv.y >= 1.0 ) return 1.0;
	// The receiver's depth may exceed 1 (ground beyond the casters' sphere): unclamped for the
	// penumbra's size, clamped for the comparison (an empty texel holds 1: lit).
	float receiverDepth = ( radius - dot( d, s ) ) / ( 2.0 * radius ) - texel;
	float depth = min( receiverDepth, 1.0 );
	float angle = 6.28318531 * lumbraInterleavedGradientNoise( gl_FragCoord.xy );
	// Blockers can only be nearer the sun than the fragment: the widest penumbra they cast has
	// radius receiverDepth · tan(α) (in map units, both scaled by 2R).
	float searchRadius = max( receiverDepth * lumbraSunAngularRadiusTan, 2.0 * texel );
	float blockerSum = 0.0;
	float blockers = 0.0;
	for ( int k = 0; k < 8; k ++ ) {
		float z = texture( lumbraSunShadowDepth, uv + searchRadius * lumbraVogelDisc( k, 8, angle ) ).r;
		if ( z < depth ) { blockerSum += z; blockers += 1.0; }
	}
	if ( blockers == 0.0 ) return 1.0;
	// Penumbra radius = blocker-to-receiver distance × tan(α) (similar triangles).
	float filterRadius = max( ( receiverDepth - blockerSum / blockers ) * lumbraSunAngularRadiusTan, texel );
	float lit = 0.0;
	for ( int k = 0; k < 16; k ++ ) {
		float z = texture( lumbraSunShadowDepth, uv + filterRadius * lumbraVogelDisc( k, 16, angle ) ).r;
		lit += z >= depth ? 1.0 : 0.0;
	}
	return lit / 16.0;
}
`;
