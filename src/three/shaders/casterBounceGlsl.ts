/**
 * GLSL of the light the augmentation bounces onto the real surface under it (the ShadowCatcher's
 * `casterAlbedo` option, docs/rendering.md "Bounce light"): where a virtual object hides part of
 * a ground point's sky, the ground sees the object instead, lit by the sun, the sky and the
 * ground. Path-traced truth (bench/augment, docs/augment.md) puts this light at 4–6 % of the
 * sunlit ground's irradiance in the object's shadow on bright ground: that shadow is too dark
 * without it.
 *
 * The object is taken as a Lambertian sphere of albedo ρ (centre c: the casters' bounding box's,
 * radius R: its mean half-extent), seen from the ground point p along v = (p − c)/|p − c|. The irradiance it gives p
 * is π·L̄·F: L̄ the object's disc-averaged radiance toward p, F the cosine-weighted share of p's
 * hemisphere it covers — exactly the share of the sky the catcher already finds hidden,
 * V₀·(1 − Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺). For a Lambert sphere (each term averaged over the
 * disc seen from p, i.e. over the hemisphere facing v weighted by n·v, whose mean normal is ⅔v):
 *   sun:    π·L̄ = ⅔·ρ·E⊥sun·Φ(α),  Φ(α) = (sin α + (π − α) cos α)/π,  cos α = v·ŝ
 *           (the Lambert sphere's phase law, normalised to Φ(0) = 1; ⅔ its geometric albedo/ρ);
 *   sky:    π·L̄ = ρ·V*·E⊥sky·(1 + ⅔ v_y)/2   (a sky of uniform radiance, tilt factor (1 + cos t)/2);
 *   ground: π·L̄ = ρ·π·L_g·(1 − ⅔ v_y)/2      (L_g: the ground the object's side facing p sees:
 *           the camera pixel's own radiance P* — the ground near p before the augmentation —
 *           where it is sunlit, P*·E_shade/E_before where the object's own sun shadow lies, in
 *           the share lumbraGroundShadowedShare finds from the point c + R·v, normal v).
 * Other shapes than spheres get the sphere's law at their bounding centre: an approximation.
 *
 * Insert after DAYLIGHT_LIGHTING_PARS and GROUND_BOUNCE_PARS (it reads the sun's and the sky's
 * uniforms, the casters' sphere lumbraSunShadowSphere, and lumbraGroundShadowedShare).
 *
 * References
 * - Russell, H. N. (1916). On the albedo of the planets and their satellites. ApJ 43, 173
 *   (the Lambert sphere's phase function and geometric albedo ⅔ρ).
 * - Howell, A Catalog of Radiation Heat Transfer Configuration Factors, C-38 (differential
 *   area to a sphere) and the tilted element's view of a hemisphere, (1 ± cos t)/2.
 */
export const CASTER_BOUNCE_SAMPLE_COUNT = 16;

export const CASTER_BOUNCE_PARS = /* glsl */ `
uniform vec3 lumbraCasterAlbedo; // ρ of the augmentation, linear, per channel
uniform vec4 lumbraCasterSphere; // the sphere standing for it: centre (world), radius (0: none)

// Irradiance on a real surface point (normal n) from the virtual objects' reflected light (see
// above). hiddenSkyShare: F, the cosine-weighted share of the point's hemisphere the objects
// cover; groundRadiance: P*; shadeShare: E_shade/E_before, the depth of a sun shadow on this
// ground; skyVisibilityBefore: V*.
vec3 lumbraCasterBounce( vec3 positionWorld, vec3 n, float hiddenSkyShare, vec3 groundRadiance, vec3 shadeShare, float skyVisibilityBefore ) {
	float radius = lumbraCasterSphere.w;
	if ( hiddenSkyShare <= 0.0 || radius <= 0.0 ) return vec3( 0.0 );
	vec3 centre = lumbraCasterSphere.xyz;
	vec3 toPoint = positionWorld - centre;
	float distance = length( toPoint );
	if ( distance <= radius ) return vec3( 0.0 );
	vec3 v = toPoint / distance;
	// The cap of the sphere the point sees: half-angle β about v, cos β = R/D.
	float cosBeta = radius / distance;
	vec3 t1 = normalize( abs( v.y ) < 0.99 ? cross( v, vec3( 0.0, 1.0, 0.0 ) ) : cross( v, vec3( 1.0, 0.0, 0.0 ) ) );
	vec3 t2 = cross( v, t1 );
	// The ground the object's side facing the point sees: sunlit, or in the object's own shadow.
	float shadowed = lumbraGroundShadowedShare( centre + radius * v, v );
	vec3 seenGround = 3.14159265 * groundRadiance * mix( vec3( 1.0 ), shadeShare, shadowed );
	vec3 sky = skyVisibilityBefore * lumbraSkyIrradiance;
	vec3 sum = vec3( 0.0 );
	float weightSum = 0.0;
	for ( int k = 0; k < ${CASTER_BOUNCE_SAMPLE_COUNT}; k ++ ) {
		// Area-uniform points of the cap (a Vogel disc lifted onto it).
		vec2 disc = lumbraVogelDisc( k, ${CASTER_BOUNCE_SAMPLE_COUNT}, 0.0 );
		float cosTheta = 1.0 - dot( disc, disc ) * ( 1.0 - cosBeta );
		float sinTheta = sqrt( max( 1.0 - cosTheta * cosTheta, 0.0 ) );
		vec2 around = length( disc ) > 0.0 ? disc / length( disc ) : vec2( 1.0, 0.0 );
		vec3 normal = cosTheta * v + sinTheta * ( around.x * t1 + around.y * t2 );
		vec3 q = centre + radius * normal;
		vec3 toSurface = q - positionWorld;
		float d2 = dot( toSurface, toSurface );
		vec3 w = toSurface * inversesqrt( d2 );
		float cosAtPoint = dot( n, w );
		float cosAtSurface = - dot( normal, w );
		if ( cosAtPoint <= 0.0 || cosAtSurface <= 0.0 ) continue;
		float weight = cosAtPoint * cosAtSurface / d2; // ∝ (n·ω) dω for equal areas
		// A Lambertian surface's irradiance at this normal: sun, sky (1 + n_y)/2, ground (1 − n_y)/2.
		vec3 irradiance = max( dot( normal, lumbraSunDirectionWorld ), 0.0 ) * lumbraSunIrradiance
			+ 0.5 * ( 1.0 + normal.y ) * sky + 0.5 * ( 1.0 - normal.y ) * seenGround;
		sum += weight * irradiance;
		weightSum += weight;
	}
	// π·L̄·F with L̄ = ρ/π · (the cosine-weighted mean irradiance of the surface seen).
	return weightSum > 0.0 ? lumbraCasterAlbedo * hiddenSkyShare * sum / weightSum : vec3( 0.0 );
}
`;
