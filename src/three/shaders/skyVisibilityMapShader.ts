/**
 * Baking a planar catcher's sky visibility (the "after / before" share of Eq. 15's sky term,
 * Σ σ_i (n·l_i)⁺ / Σ (n·l_i)⁺) into a small texture, once per change of the sky shadows, so the
 * catcher's pixels do one look-up instead of N (the catcher covers most of the screen; the
 * object few pixels).
 *
 * The map covers the whole plane with a warp centred under the casters: per local axis,
 * u = ½ + ½·t/(|t| + s) for t = x − x₀, s = the casters' radius: fine texels at the contact
 * shadow, coarse ones far out where the sky's occlusion is smooth, no edge.
 */
import { DAYLIGHT_LIGHTING_PARS } from './daylightLightingGlsl.js';

/** GLSL of the warp and its inverse. */
export const SKY_MAP_WARP = /* glsl */ `
uniform vec2 lumbraSkyMapCentreLocal; // x₀, z₀ in the catcher's frame
uniform float lumbraSkyMapScale;      // s, world units
vec2 lumbraSkyMapUv( vec2 positionLocalXz ) {
	vec2 t = positionLocalXz - lumbraSkyMapCentreLocal;
	return 0.5 + 0.5 * t / ( abs( t ) + lumbraSkyMapScale );
}
vec2 lumbraSkyMapPositionLocal( vec2 uv ) {
	vec2 w = 2.0 * uv - 1.0;
	return lumbraSkyMapCentreLocal + lumbraSkyMapScale * w / ( 1.0 - abs( w ) );
}
`;

export const SKY_VISIBILITY_MAP_SHADER = Object.freeze({
  name: 'LumbraSkyVisibilityBake',
  uniforms: {},
  vertexShader: /* glsl */ `
varying vec2 vLumbraMapUv;
void main() {
	vLumbraMapUv = position.xy * 0.5 + 0.5;
	gl_Position = vec4( position.xy, 0.0, 1.0 );
}
`,
  fragmentShader: /* glsl */ `
varying vec2 vLumbraMapUv;
uniform mat4 lumbraCatcherMatrixWorld;
uniform vec3 lumbraCatcherNormalWorld;
${DAYLIGHT_LIGHTING_PARS}
${SKY_MAP_WARP}
void main() {
	vec2 xz = lumbraSkyMapPositionLocal( vLumbraMapUv );
	vec3 positionWorld = ( lumbraCatcherMatrixWorld * vec4( xz.x, 0.0, xz.y, 1.0 ) ).xyz;
	vec3 sums = lumbraSkyCosineSums3( positionWorld, lumbraCatcherNormalWorld, vec3( 0.0 ), true );
	// r: the sky's share with its radiance weights; g: the geometric share (the same for the
	// uniform sky), which the caster bounce needs.
	gl_FragColor = sums.y > 0.0 ? vec4( sums.x / sums.y, sums.z / sums.y, 0.0, 1.0 ) : vec4( 1.0, 1.0, 0.0, 1.0 );
}
`,
});
