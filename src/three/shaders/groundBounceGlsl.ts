/**
 * GLSL of the ground's bounce light on the augmentation (docs/rendering.md, "Bounce light"): the
 * lit and shadow patches are the ground's radiance in camera units, exactly (Eq. 6, 7 with c = 1),
 * so a surface of the object that faces down is lit by them: an unoccluded level ground of
 * radiance L gives a surface tilted t from up the irradiance π·L·(1 − cos t)/2 (the view factor
 * of an infinite plane from a tilted differential element). Where the object's own sun shadow
 * lies on the ground, the ground there has the shadow patch's radiance instead: the share of the
 * seen ground in that shadow is found with 16 cosine-weighted directions toward the ground, each
 * looked up once in the rig's sun shadow map.
 *
 * Insert after DAYLIGHT_LIGHTING_PARS (it uses the sun map's uniforms, lumbraShadowRight,
 * lumbraVogelDisc and lumbraInterleavedGradientNoise). Frames: world, y up.
 *
 * References
 * - Howell, A Catalog of Radiation Heat Transfer Configuration Factors: differential planar
 *   element to an infinite plane, F = (1 − cos t)/2.
 * - Bertolini & Madsen 2020, Eq. 6, 7 (the patches' radiance), Fig. 5 (the missing bounce).
 */
export const GROUND_BOUNCE_SAMPLE_COUNT = 16;

export const GROUND_BOUNCE_PARS = /* glsl */ `
uniform vec3 lumbraGroundRadianceLit;     // L of the sunlit ground (the lit patch), camera units
uniform vec3 lumbraGroundRadianceShadow;  // L of the ground in shadow (the shadow patch)
uniform float lumbraGroundHeightWorld;    // the ground plane, y = this (world)

// 1 where the sun reaches positionWorld past the casters, 0 where one blocks it (one look-up).
float lumbraSunVisibilityHard( vec3 positionWorld ) {
	float radius = lumbraSunShadowSphere.w;
	vec3 s = lumbraSunShadowDirectionWorld;
	vec3 right = lumbraShadowRight( s );
	vec3 up = cross( s, right );
	vec3 d = positionWorld - lumbraSunShadowSphere.xyz;
	vec2 uv = vec2( dot( d, right ), dot( d, up ) ) / ( 2.0 * radius ) + 0.5;
	if ( uv.x <= 0.0 || uv.y <= 0.0 || uv.x >= 1.0 || uv.y >= 1.0 ) return 1.0;
	float texel = 1.0 / float( textureSize( lumbraSunShadowDepth, 0 ).x );
	float depth = min( ( radius - dot( d, s ) ) / ( 2.0 * radius ) - 2.0 * texel, 1.0 );
	return texture( lumbraSunShadowDepth, uv ).r >= depth ? 1.0 : 0.0;
}

// The share of the ground a surface at positionWorld (normal normalWorld, unit) sees that lies
// in the casters' sun shadow, cosine-weighted; 0 without casters or sun.
float lumbraGroundShadowedShare( vec3 positionWorld, vec3 normalWorld ) {
	float height = positionWorld.y - lumbraGroundHeightWorld;
	bool sunShadows = lumbraSunShadowSphere.w > 0.0 && lumbraSunIrradiance.r + lumbraSunIrradiance.g + lumbraSunIrradiance.b > 0.0;
	if ( ! sunShadows || height <= 0.0 ) return 0.0;
	// Directions cosine-distributed about straight down (a Vogel disc lifted onto the lower
	// hemisphere), re-weighted by (n·ω)⁺ / (−ω_y) to the surface's own cosine lobe.
	float angle = 6.28318531 * lumbraInterleavedGradientNoise( gl_FragCoord.yx + 7.0 );
	float shadowed = 0.0;
	float weightSum = 0.0;
	for ( int k = 0; k < ${GROUND_BOUNCE_SAMPLE_COUNT}; k ++ ) {
		vec2 disc = lumbraVogelDisc( k, ${GROUND_BOUNCE_SAMPLE_COUNT}, angle );
		float down = sqrt( max( 1.0 - dot( disc, disc ), 0.0025 ) );
		vec3 direction = vec3( disc.x, - down, disc.y );
		float weight = max( dot( normalWorld, direction ), 0.0 ) / down;
		if ( weight <= 0.0 ) continue;
		vec3 groundPoint = positionWorld + direction * ( height / down );
		shadowed += weight * ( 1.0 - lumbraSunVisibilityHard( groundPoint ) );
		weightSum += weight;
	}
	return weightSum > 0.0 ? shadowed / weightSum : 0.0;
}

// Irradiance on a surface at positionWorld, normal normalWorld (unit), from the ground below.
vec3 lumbraGroundIrradiance( vec3 positionWorld, vec3 normalWorld ) {
	float viewFactor = 0.5 * ( 1.0 - normalWorld.y ); // (1 − cos t)/2
	float height = positionWorld.y - lumbraGroundHeightWorld;
	if ( viewFactor <= 0.0 || height <= 0.0 ) return vec3( 0.0 );
	float shadowed = lumbraGroundShadowedShare( positionWorld, normalWorld );
	return 3.14159265 * viewFactor * mix( lumbraGroundRadianceLit, lumbraGroundRadianceShadow, shadowed );
}
`;
