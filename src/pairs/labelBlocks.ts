/**
 * Block moves for the shadow labelling (shadowLabels.ts): iterated conditional modes changes one
 * region at a time, and so stops at a local minimum that the relit-continuity energy
 *   E(x) = Σ over boundaries (a, b) of w_ab · min(‖(μ_a + x_a·d*) − (μ_b + x_b·d*)‖², T²)
 * does not prefer. Inside a shadow, neighbouring shadow regions continue each other under the
 * same label, whichever it is; a region of it that is still labelled lit pays at its one boundary
 * with the labelled shadow, but gains at its boundaries with the rest of the unlabelled shadow,
 * so when a shadow's outline is broken (texture, a superpixel that straddles the penumbra), a
 * large part of it can stay labelled lit although labelling all of it shadow costs less: only its
 * outer boundary changes cost, and there it steps to the lit ground by d*.
 *
 * So, after ICM, whole blocks are tried: a block is a connected set of regions of one label whose
 * boundaries are continuous under that label (‖μ_a − μ_b‖ < T, the energy's own truncation: same
 * material, same light), and flipping a block changes only the terms on its outer boundary
 * (inside, every difference is unchanged). A lit block whose flip to shadow lowers E is flipped
 * (the largest decrease first, one at a time, the blocks then rebuilt), and ICM is run again; this
 * repeats until no block lowers E. Every move lowers E, so it ends. Only lit blocks are tried: the
 * failure is a shadow left unfinished, and ICM's shadow labels grew from the supported steps, the
 * evidence; for a β* that is off, the lowest E can be no shadow at all (on one shared pair every
 * shadow block flipped to lit), which the modes' search, not the mask, must judge. The clip rule
 * stays: a block with a region that relit by 1/β* would pass the clip level cannot become shadow.
 *
 * This is the classic remedy for single-site updates (block or cluster moves: Besag 1986, Sec. 3;
 * Swendsen & Wang 1987 build clusters from bonds the same way).
 *
 * References
 * - Besag, J. (1986). On the statistical analysis of dirty pictures. JRSS B 48(3).
 * - Swendsen, R. H. & Wang, J.-S. (1987). Nonuniversal critical dynamics in Monte Carlo
 *   simulations. Phys. Rev. Lett. 58(2).
 */
import { icmSweeps, type LabelEnergy } from './labelEnergy.js';

/** Rounds of block moves (each followed by ICM) at most; each round flips one block. */
const MAX_ROUNDS = 64;

/** Lowers `energy` (labelEnergy.ts) from ICM's `labels` (changed in place and returned) by block moves. */
export function blockMoves(energy: LabelEnergy, labels: Uint8Array, maxSweeps = 60): Uint8Array {
  const { graph, canBeShadow, cost, through, truncation2: t2 } = energy;
  const { count, meanLog: m, edgeA, edgeB, edgeLength, edgesOf, size } = graph;
  // Every boundary of the energy: the graph's, and the supported pairs that meet through a
  // penumbra strip.
  const nbr: { j: number; w: number }[][] = Array.from({ length: count }, () => []);
  for (let i = 0; i < count; i++) {
    for (const e of edgesOf[i]!) {
      const j = edgeA[e] === i ? edgeB[e]! : edgeA[e]!;
      nbr[i]!.push({ j, w: edgeLength[e]! });
    }
    for (const t of through[i]!) nbr[i]!.push({ j: t.b, w: t.w });
  }
  const rawDistance2 = (a: number, b: number) => {
    let s = 0;
    for (let c = 0; c < 3; c++) s += (m[a * 3 + c]! - m[b * 3 + c]!) ** 2;
    return s;
  };
  const block = new Int32Array(count);
  for (let round = 0; round < MAX_ROUNDS; round++) {
    block.fill(-1);
    let bestGain = 0;
    let bestMembers: number[] | null = null;
    for (let s = 0; s < count; s++) {
      if (block[s] !== -1 || size[s]! === 0) continue;
      const members = [s];
      block[s] = s;
      for (let k = 0; k < members.length; k++) {
        const i = members[k]!;
        for (const { j } of nbr[i]!) {
          if (block[j] !== -1 || labels[j] !== labels[s] || size[j]! === 0) continue;
          if (rawDistance2(i, j) >= t2) continue;
          block[j] = s;
          members.push(j);
        }
      }
      const x = labels[s]!;
      // Only lit blocks are tried: ICM's shadow labels grew from the supported steps (evidence).
      if (x === 1 || members.some((i) => !canBeShadow[i])) continue;
      let delta = 0;
      for (const i of members) {
        for (const { j, w } of nbr[i]!) {
          if (block[j] === s) continue;
          delta += w * (cost(i, 1 - x, j, labels[j]!) - cost(i, x, j, labels[j]!));
        }
      }
      if (-delta > bestGain) {
        bestGain = -delta;
        bestMembers = members;
      }
    }
    if (!bestMembers) break;
    for (const i of bestMembers) labels[i] = 1 - labels[i]!;
    icmSweeps(energy, labels, maxSweeps);
  }
  return labels;
}
