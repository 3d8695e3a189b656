/**
 * GLSL shared by the sampler's passes: the parameter texture, the frame's pixels in linear light,
 * Eq. 11's luminance and the vertex shaders that cover a target.
 *
 * References
 * - Bertolini & Madsen 2020, Eq. 11 (Y = 0.2126 R + 0.7152 G + 0.0722 B).
 * - IEC 61966-2-1:1999 (the sRGB decode, here as a 256-entry table of srgbToLinear(v / 255)).
 */

/**
 * `paramAt(i)`: texel i of the per-frame parameter texture (layout in gpuLayout.ts).
 * `patchBlockRows(p)`: the rows [x, y) of the block-sum textures that hold patch p's atlas rows;
 * none for p ≥ the frame's patch count (a per-patch pass drawn wider than the patches: samplerGpu.ts).
 */
export const PARAMS_GLSL = /* glsl */ `
uniform sampler2D uParams;
vec4 paramAt(int i) {
  return texelFetch(uParams, ivec2(i % PARAM_TEXTURE_WIDTH, i / PARAM_TEXTURE_WIDTH), 0);
}
ivec2 patchBlockRows(int p) {
  if (p >= int(paramAt(PARAM_FRAME).z)) return ivec2(0);
  vec4 rowsOf = paramAt(PARAM_LAYOUT + p);
  return ivec2(int(rowsOf.x) / BLOCK_HEIGHT, (int(rowsOf.x) + int(rowsOf.y)) / BLOCK_HEIGHT);
}
`;

/** Eq. 11, in the order the CPU path adds its terms. */
export const LUMINANCE_GLSL = /* glsl */ `
float relativeLuminance(vec3 c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; // Eq. 11
}
`;

/**
 * The frame: `frameLinear(px, info)` is the linear RGB of pixel px (column, row from the top).
 * `FrameInfo` is read once per fragment from the parameter texture. An sRGB source is decoded
 * through the table (the same float32 values as the CPU's `linearImageFromSrgb8`), so both paths
 * start from identical numbers; a linear source is taken as it is.
 */
export const FRAME_GLSL = /* glsl */ `
uniform sampler2D uFrame;
uniform sampler2D uSrgbLut;
struct FrameInfo {
  ivec2 size;
  bool linearSource;
  bool bottomUp;
  float clipLinear;
};
FrameInfo frameInfo() {
  vec4 f = paramAt(PARAM_FRAME);
  vec4 s = paramAt(PARAM_SOURCE);
  return FrameInfo(ivec2(f.xy), s.x > 0.5, s.y > 0.5, f.w);
}
vec3 frameLinear(ivec2 px, FrameInfo info) {
  int row = info.bottomUp ? info.size.y - 1 - px.y : px.y;
  vec3 c = texelFetch(uFrame, ivec2(px.x, row), 0).rgb;
  if (info.linearSource) return c;
  ivec3 code = ivec3(round(clamp(c, 0.0, 1.0) * 255.0));
  return vec3(
    texelFetch(uSrgbLut, ivec2(code.r, 0), 0).r,
    texelFetch(uSrgbLut, ivec2(code.g, 0), 0).r,
    texelFetch(uSrgbLut, ivec2(code.b, 0), 0).r);
}
// The sRGB decode in ALU (IEC 61966-2-1, sec. 5.2): for passes that read every pixel.
vec3 frameLinearFast(ivec2 px, FrameInfo info) {
  vec3 c = texelFetch(uFrame, ivec2(px.x, info.bottomUp ? info.size.y - 1 - px.y : px.y), 0).rgb;
  if (info.linearSource) return c;
  return mix(pow((c + 0.055) / 1.055, vec3(2.4)), c / 12.92, lessThanEqual(c, vec3(0.04045)));
}
bool isFiniteRgb(vec3 c) {
  return !(any(isnan(c)) || any(isinf(c)));
}
`;

/** One triangle that covers the whole viewport (no vertex buffer: gl_VertexID only). */
export const FULLSCREEN_VERTEX_GLSL = /* glsl */ `
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
`;

/**
 * Instance p covers the atlas rows of patch p (two triangles) in a target PARAM_SOURCE.w rows
 * high (the atlas capacity); fragments know their patch from vPatch.
 */
export const PATCH_ROWS_VERTEX_GLSL = /* glsl */ `
${PARAMS_GLSL}
flat out int vPatch;
void main() {
  vec4 rowsOf = paramAt(PARAM_LAYOUT + gl_InstanceID);
  float capacity = paramAt(PARAM_SOURCE).w;
  float y0 = rowsOf.x / capacity * 2.0 - 1.0;
  float y1 = (rowsOf.x + rowsOf.y) / capacity * 2.0 - 1.0;
  int v = gl_VertexID;
  float x = (v == 1 || v == 4 || v == 5) ? 1.0 : -1.0;
  float y = (v == 2 || v == 3 || v == 5) ? y1 : y0;
  gl_Position = vec4(x, y, 0.0, 1.0);
  vPatch = gl_InstanceID;
}
`;
