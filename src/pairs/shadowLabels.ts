/**
 * Which superpixels lie in the sun shadow, given the shadow's shared step d* = −ln β*.
 *
 * Relighting a shadowed region by 1/β* (adding d* in log space) must make it continue its lit
 * surroundings of the same material; a material edge stays an edge whichever side is relit. So the
 * labelling x (1: shadow) minimises, over the boundaries (a, b) with length w,
 *   E(x) = Σ w · min(‖(μ_a + x_a·d*) − (μ_b + x_b·d*)‖², T²),
 * truncated at T (< ‖d*‖) so that a material edge costs the same under any labelling. The energy
 * is not submodular (no exact graph cut), so it is lowered by iterated conditional modes
 * (Besag 1986) from the dark sides of the edges that carry d*; it converges in a few sweeps and
 * grows the labels from the shadow's outline into its inside. Regions that meet only through a
 * thin penumbra strip (shadowEdges.ts) are joined in the energy by that pair's outline length.
 *
 * References
 * - Besag, J. (1986). On the statistical analysis of dirty pictures. JRSS B 48(3) (ICM).
 */
import { icmSweeps, type LabelEnergy } from './labelEnergy.js';
import type { ShadowEdge } from './shadowEdges.js';

/** ICM's labels (1: shadow) under `energy` (labelEnergy.ts), started from the supported edges. */
export function shadowLabels(
  energy: LabelEnergy,
  supportedEdges: readonly ShadowEdge[],
  maxSweeps = 60,
): Uint8Array {
  const { count } = energy.graph;
  const labels = new Uint8Array(count);
  // Initialise from the supported edges: dark side shadow unless it is more often a bright side.
  const vote = new Float64Array(count);
  for (const e of supportedEdges) {
    vote[e.dark] = vote[e.dark]! + e.weight;
    vote[e.bright] = vote[e.bright]! - e.weight;
  }
  for (let i = 0; i < count; i++) labels[i] = vote[i]! > 0 && energy.canBeShadow[i] ? 1 : 0;
  icmSweeps(energy, labels, maxSweeps);
  return labels;
}
