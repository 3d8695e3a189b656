/**
 * From one frame's patch samples to the estimator's lit/shadow pairs (src/estimate's
 * `PairInput`), without allocating per frame: the pair objects are made once per patch set and
 * refilled; a pair enters only when both its patches are measurements — usable (in view, found if
 * tracked) and with at least one robust, unclipped pixel (a patch whose pixels are all clipped
 * measures nothing). A pair with only one patch so far (a person has tapped the lit patch and not
 * yet the shadow) is kept, sampled and never estimated; two lit or two shadow patches in one pair
 * are a mistake and throw. `leftOut` says in words which pairs were left out of the last frame and
 * why ('' when none was), `reason` why there is no usable pair; both are built when a patch's state
 * changes, not every frame.
 */
import type { PairInput } from '../estimate/pairAssessment.js';
import type { Rgb } from '../radiometry/rgb.js';
import type { PatchResult, SampleResult } from './sampleResult.js';
import type { PreparedPatch } from './samplerPatch.js';

/** A PatchMeasurement whose fields the pairs refill in place. */
interface Measurement {
  meanLinear: Rgb;
  pixelCount: number;
  standardDeviation: Rgb;
  clippedFraction: number;
}

interface PairSlot {
  id: string;
  /** Patch indices; −1: the pair has no such patch (yet). */
  lit: number;
  shadow: number;
  input: PairInput & { lit: Measurement; shadow: Measurement };
}

/** Why a patch gives no measurement this frame (null: it gives one), as a state key. */
function unavailable(patch: PatchResult): string | null {
  if (!patch.usable) return patch.visibility;
  if (patch.statistics.robustPixelCount === 0) return 'no-valid-pixels';
  return null;
}

/** The pair's confidence as its patches give it (the lit patch's first), or nothing. */
function pairConfidence(
  lit: PreparedPatch | undefined,
  shadow: PreparedPatch | undefined,
): { confidence?: number } {
  const confidence = lit?.source.pairConfidence ?? shadow?.source.pairConfidence;
  return confidence === undefined ? {} : { confidence };
}

export class SamplePairs {
  /** The usable pairs of the last `read`, in patch order. Reused: read before the next `read`. */
  readonly pairs: PairInput[] = [];
  /** Why there is no usable pair (meaningful when `pairs` is empty). */
  reason = 'no frame sampled yet';
  /** Which pairs the last `read` left out and why; '' when it left out none. */
  leftOut = '';
  /** Pairs with both a lit and a shadow patch (only those can be measured). */
  readonly completeCount: number;
  private readonly slots: PairSlot[] = [];
  private readonly patchState: (string | null)[];
  private readonly patchReason: string[];

  /** Groups the patches by pair: at most one lit and one shadow patch each (a RangeError otherwise). */
  constructor(patches: readonly PreparedPatch[]) {
    const byPair = new Map<string, { lit: number[]; shadow: number[] }>();
    patches.forEach((p, i) => {
      const group = byPair.get(p.source.pair) ?? { lit: [], shadow: [] };
      group[p.source.label].push(i);
      byPair.set(p.source.pair, group);
    });
    for (const [id, group] of byPair) {
      if (group.lit.length > 1 || group.shadow.length > 1) {
        throw new RangeError(
          `pair "${id}" has ${group.lit.length} lit and ${group.shadow.length} shadow patches; it needs one of each`,
        );
      }
      const litIndex = group.lit[0] ?? -1,
        shadowIndex = group.shadow[0] ?? -1;
      const lit = patches[litIndex],
        shadow = patches[shadowIndex];
      this.slots.push({
        id,
        lit: litIndex,
        shadow: shadowIndex,
        input: {
          id,
          lit: { meanLinear: [0, 0, 0], pixelCount: 0, standardDeviation: [0, 0, 0], clippedFraction: 0 },
          shadow: { meanLinear: [0, 0, 0], pixelCount: 0, standardDeviation: [0, 0, 0], clippedFraction: 0 },
          litNormalWorld: lit?.normalWorld ?? [0, 1, 0],
          skyVisibilityLit: lit?.skyVisibility ?? 1,
          skyVisibilityShadow: shadow?.skyVisibility ?? 1,
          ...pairConfidence(lit, shadow),
        },
      });
    }
    this.completeCount = this.slots.filter((slot) => slot.lit >= 0 && slot.shadow >= 0).length;
    this.patchState = patches.map(() => '');
    this.patchReason = patches.map(() => '');
    if (this.completeCount === 0)
      this.reason = this.leftOut = this.slots.length === 0 ? 'no patches' : this.describe();
  }

  /** Fills `pairs` from a sample; returns whether at least one pair is usable. */
  read(sample: SampleResult): boolean {
    this.pairs.length = 0;
    let changed = false;
    for (let p = 0; p < sample.patches.length; p++) {
      const patch = sample.patches[p]!;
      const state = unavailable(patch);
      if (state !== this.patchState[p]) {
        this.patchState[p] = state;
        this.patchReason[p] =
          state === null
            ? ''
            : `${patch.label} patch "${patch.id}" ${state === 'no-valid-pixels' ? 'has no unclipped pixel' : `${patch.reason} (${patch.visibility})`}`;
        changed = true;
      }
    }
    for (const slot of this.slots) {
      if (slot.lit < 0 || slot.shadow < 0) continue;
      if (this.patchState[slot.lit] !== null || this.patchState[slot.shadow] !== null) continue;
      copyMeasurement(sample.patches[slot.lit]!, slot.input.lit);
      copyMeasurement(sample.patches[slot.shadow]!, slot.input.shadow);
      // V as the sampler holds it for this frame: the patch's own, its tilt's (1 + cos t)/2, or
      // what planes gave it later (PatchSampler.setPatchSkyVisibility).
      slot.input.skyVisibilityLit = sample.patches[slot.lit]!.skyVisibility;
      slot.input.skyVisibilityShadow = sample.patches[slot.shadow]!.skyVisibility;
      this.pairs.push(slot.input);
    }
    if (changed) {
      this.leftOut = this.describe();
      this.reason = this.leftOut === '' ? 'every pair is measured' : this.leftOut;
    }
    return this.pairs.length > 0;
  }

  private describe(): string {
    const parts: string[] = [];
    for (const slot of this.slots) {
      if (slot.lit < 0 || slot.shadow < 0) {
        parts.push(`pair "${slot.id}" has no ${slot.lit < 0 ? 'lit' : 'shadow'} patch`);
        continue;
      }
      const why = [this.patchReason[slot.lit], this.patchReason[slot.shadow]]
        .filter((r) => r !== '')
        .join(' and ');
      if (why !== '') parts.push(`pair "${slot.id}": ${why}`);
    }
    return parts.join('; ');
  }
}

/** The robust mean and its trust, as the estimator takes them (measurementFromStatistics). */
function copyMeasurement(patch: PatchResult, target: Measurement): void {
  const s = patch.statistics;
  for (let c = 0; c < 3; c++) {
    target.meanLinear[c] = s.robustMean[c]!;
    target.standardDeviation[c] = s.standardDeviation[c]!;
  }
  target.pixelCount = s.robustPixelCount;
  target.clippedFraction = s.clippedFraction;
}
