/**
 * The bundled sample's cloud, as its generator makes it (bench/scenes/lumbra_scenes/sample.py:
 * CLOUD_START_S, CLOUD_END_S, CLOUD_EDGE_S), and the colour measures the app tests score with.
 * One copy for every test that splits the sample's frames into sunny and covered.
 */
import { relativeLuminance } from '../../src/radiometry/luminance.js';

/** The cloud starts to cover the sun at 3.0 s, covers it fully 0.6 s later, clears from 6.6 s. */
export const CLOUD_START_S = 3.0;
export const CLOUD_END_S = 6.6;
export const CLOUD_EDGE_S = 0.6;
/** How long after an edge a filtered estimate is given to follow the light (tests' choice). */
export const SETTLE_S = 0.5;

/** Clear (no cloud and settled), covered (full cloud and settled), or in between. */
export function cloudPhase(timeS: number): 'clear' | 'covered' | 'edge' {
  if (timeS < CLOUD_START_S || timeS > CLOUD_END_S + CLOUD_EDGE_S + SETTLE_S) return 'clear';
  if (timeS > CLOUD_START_S + CLOUD_EDGE_S + SETTLE_S && timeS < CLOUD_END_S) return 'covered';
  return 'edge';
}

/** The angle between two RGB vectors, degrees (chromaticity error, Hordley & Finlayson 2006). */
export function angleDeg(a: readonly number[], b: readonly number[]): number {
  const dot = a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
  const n = Math.hypot(a[0]!, a[1]!, a[2]!) * Math.hypot(b[0]!, b[1]!, b[2]!);
  return (Math.acos(Math.min(1, dot / n)) * 180) / Math.PI;
}

/** Y of a linear RGB triple (Eq. 11, the core's weights). */
export const luminance = (c: readonly number[]): number => relativeLuminance(c[0]!, c[1]!, c[2]!);
