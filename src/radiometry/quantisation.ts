/**
 * How a frame's channels were quantised before lumbra decoded them: integer code values 0 … maxCode
 * of the encoded value, through a transfer function. A decoded pixel can only take the decodes of
 * those codes, so two pixels one code apart differ by one code step in linear light, however alike
 * their radiances were. The robust patch mean needs that step (patchStatistics.ts): a dark patch's
 * pixels often sit on two or three codes, and its MAD then reads 0 whatever the real spread.
 *
 * One code step at linear level L is Δ(L) = (dL/dE) / maxCode, dL/dE the transfer's decode slope
 * at L's encoded value E. For 8-bit sRGB it grows from 1/(12.92·255) ≈ 3·10⁻⁴ on the toe to
 * 8.9·10⁻³ at white; at code 30 (linear 0.013) it is 7.1·10⁻⁴, 5.4 % of the value.
 */
import { srgbDecodeSlopeAtLinear } from './srgb.js';

export interface Quantisation {
  /** The transfer from encoded value to linear light: the sRGB curve, or the identity. */
  readonly transfer: 'srgb' | 'linear';
  /** Largest code value: the encoded value is code / maxCode (255 for 8 bits, 65535 for 16). */
  readonly maxCode: number;
}

/** 8-bit sRGB: phone video, PNG, JPEG. */
export const SRGB8_QUANTISATION: Quantisation = Object.freeze({ transfer: 'srgb', maxCode: 255 });
/** 16-bit linear (a 16-bit PNG holding linear values). */
export const LINEAR16_QUANTISATION: Quantisation = Object.freeze({ transfer: 'linear', maxCode: 65535 });

/**
 * Δ(L): the linear-light size of one code step at linear level `linear`. For a luminance level
 * this is the step of a grey pixel whose three channels all move by one code (the luminance
 * weights add up to 1); a coloured pixel's luminance step Σ w_c·Δ(L_c) is no larger (for linear
 * codes it is equal; for sRGB, Δ(L) ∝ L^(7/12) is concave, so Jensen's inequality bounds it, up
 * to the 2 % jump of the slope at the toe's knee).
 */
export function codeStepLinear(quantisation: Quantisation, linear: number): number {
  const level = Math.min(Math.max(linear, 0), 1);
  const slope = quantisation.transfer === 'srgb' ? srgbDecodeSlopeAtLinear(level) : 1;
  return slope / quantisation.maxCode;
}
