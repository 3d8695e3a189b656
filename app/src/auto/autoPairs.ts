/**
 * The Auto control (issue 10): automatic lit/shadow pairs in every mode. Press **Auto**: the
 * current frame goes to the worker (pairProposer.ts); the proposals come back outlined on the
 * picture (proposalOverlay.ts); tap one away, then **Accept** the rest. The mode turns the accepted
 * ones into its own patches (`AutoHost.setAutoPairs`): world patches on the ground plane in
 * playback and AR, tracked image patches in camera mode; tapped pairs stay beside them.
 *
 * Once accepted, Auto watches the estimates: when no automatic pair has been a measurement that
 * counts (usable, status ok or sun-covered, not flagged inconsistent) for `lostEstimates` estimates
 * in a row — the patches left the view, the tracker lost them, they disagree with the rest — it
 * proposes again on the frame then shown and takes the new proposals at once (the person chose Auto
 * already; a new proposal can still be tapped away). Re-proposals are at least `reproposeMs` apart.
 *
 * Per estimate (`observe`) nothing is allocated: a loop over the estimate's pairs and two counters.
 */
import type { DaylightEstimate, GroundView, PixelRect, RecordingPlane, Vec3 } from '../../../src/index.js';
import type { PairProposer } from './pairProposer.js';

/** idle: never pressed; proposing: the worker has the frame; offered: outlines shown, waiting for Accept; on: accepted and watching. */
export type AutoState = 'idle' | 'proposing' | 'offered' | 'on';

export interface AutoProposal {
  /** The pair id the mode gives its patches: 'auto-1', 'auto-2', … (never reused in a session). */
  id: string;
  confidence: number;
  /** β per channel as the proposal measured it on the analysis image. */
  beta: readonly number[];
  /** The regions' outlines (convex hulls), frame pixels [u, v]. */
  shadowOutlinePx: readonly (readonly [number, number])[];
  litOutlinePx: readonly (readonly [number, number])[];
  /** The rectangles measured: the largest inside each region, frame pixels. */
  shadowRectPx: PixelRect;
  litRectPx: PixelRect;
  /** Tapped away by the person. */
  rejected: boolean;
}

/** A frame to propose on, and what is known of its view. */
export interface AutoFrame {
  source: ImageBitmapSource;
  width: number;
  height: number;
  sunDirectionWorld: Vec3 | null;
  groundView: GroundView | null;
  /**
   * Known planar surfaces, world frame (AR's detected planes, a version 3 recording's `planes`):
   * with a camera ground view, pixels that see one of them before the ground are not proposed.
   * The same array object while they have not changed (the proposer sends them on a change only);
   * absent or null: none known (camera mode).
   */
  planesWorld?: readonly RecordingPlane[] | null;
}

/** What a mode gives Auto. */
export interface AutoHost {
  /**
   * The frame on screen now, or null when there is none yet; or a promise of it, where the pixels
   * can only be read at a later moment (AR: inside the next XR frame).
   */
  autoFrame(): AutoFrame | null | Promise<AutoFrame | null>;
  /** The accepted pairs (none rejected) replace the automatic pairs the mode had; [] removes them. */
  setAutoPairs(pairs: readonly AutoProposal[]): void;
  /** Proposals are on screen and waiting (pause playback), or no longer (resume). */
  setOffering?(offering: boolean): void;
}

export interface AutoPairsOptions {
  /** Estimates in a row without a counting automatic pair before Auto proposes again. */
  lostEstimates: number;
  /** Least time between two proposals made by Auto itself, ms. */
  reproposeMs: number;
}

export const DEFAULT_AUTO_PAIRS_OPTIONS: Readonly<AutoPairsOptions> = Object.freeze({
  // ≈ 0.7 s at 30 fps: longer than a patch that blinks out for a frame, short enough to recover.
  lostEstimates: 20,
  reproposeMs: 3000,
});

const COUNTING: ReadonlySet<string> = new Set(['ok', 'sun-covered']);

export class AutoPairs {
  readonly options: AutoPairsOptions;
  state: AutoState = 'idle';
  /** One sentence: what Auto is doing or why it found nothing. */
  reason = 'press Auto to find lit and shadowed ground automatically';
  /** The current proposals (offered or accepted), best first. */
  proposals: AutoProposal[] = [];
  /** Proposals made, and how many of them Auto made itself (lost patches, low consistency). */
  proposalCount = 0;
  reproposalCount = 0;
  /** The last proposal's time in the worker and from the request to the result, ms. */
  lastWorkerMs = 0;
  lastTotalMs = 0;
  private nextPair = 1;
  private badEstimates = 0;
  private lastProposeMs = -Infinity;
  private disposed = false;
  private awaitingFrame = false;
  /** Bumped by every proposal and reset: a result that comes back after a reset is dropped. */
  private generation = 0;

  constructor(
    private readonly host: AutoHost,
    private readonly proposer: PairProposer,
    private readonly onChange: () => void,
    options: Partial<AutoPairsOptions> = {},
  ) {
    this.options = { ...DEFAULT_AUTO_PAIRS_OPTIONS, ...options };
  }

  /** The Auto button: propose on the frame on screen and offer the result. */
  start(): void {
    this.propose(false);
  }

  /** The Accept button: the proposals not tapped away become the mode's automatic pairs. */
  accept(): void {
    if (this.state !== 'offered') return;
    this.proposals = this.proposals.filter((p) => !p.rejected);
    this.host.setOffering?.(false);
    this.host.setAutoPairs(this.proposals);
    this.state = this.proposals.length > 0 ? 'on' : 'idle';
    this.reason =
      this.proposals.length > 0
        ? `${this.proposals.length} automatic pair${this.proposals.length === 1 ? '' : 's'} in use`
        : 'every proposal was tapped away';
    this.badEstimates = 0;
    this.onChange();
  }

  /** A tap on a proposal's outline: away with it (again: back). Accepted ones are removed at once. */
  toggle(id: string): void {
    const proposal = this.proposals.find((p) => p.id === id);
    if (!proposal) return;
    if (this.state === 'offered') proposal.rejected = !proposal.rejected;
    else if (this.state === 'on') {
      this.proposals = this.proposals.filter((p) => p !== proposal);
      this.host.setAutoPairs(this.proposals);
      if (this.proposals.length === 0) {
        this.state = 'idle';
        this.reason = 'every automatic pair was tapped away';
      }
    }
    this.onChange();
  }

  /** Auto off: the automatic pairs are removed; tapped ones stay. */
  stop(): void {
    if (this.state === 'offered') this.host.setOffering?.(false);
    this.state = 'idle';
    this.proposals = [];
    this.host.setAutoPairs([]);
    this.reason = 'automatic pairs off';
    this.onChange();
  }

  /** A new mode: forget everything without asking the old mode to remove its patches (it is gone). */
  reset(): void {
    this.generation++;
    this.state = 'idle';
    this.proposals = [];
    this.badEstimates = 0;
    this.reason = 'press Auto to find lit and shadowed ground automatically';
    this.onChange();
  }

  /** After each estimate (no allocation): proposes again when the automatic pairs stopped counting. */
  observe(estimate: Readonly<DaylightEstimate>, nowMs: number): void {
    if (this.state !== 'on') return;
    let counting = false;
    for (const pair of estimate.pairs)
      if (pair.id.startsWith('auto-') && pair.weight > 0 && COUNTING.has(pair.status)) counting = true;
    this.badEstimates = counting ? 0 : this.badEstimates + 1;
    if (this.badEstimates < this.options.lostEstimates) return;
    if (nowMs - this.lastProposeMs < this.options.reproposeMs) return;
    this.badEstimates = 0;
    this.propose(true);
  }

  private propose(accept: boolean): void {
    if (this.disposed || this.proposer.busy || this.awaitingFrame) return;
    const frame = this.host.autoFrame();
    if (frame instanceof Promise) {
      this.awaitingFrame = true;
      const generation = this.generation;
      void frame.then((f) => {
        this.awaitingFrame = false;
        if (!this.disposed && generation === this.generation) this.proposeOn(f, accept);
      });
      return;
    }
    this.proposeOn(frame, accept);
  }

  private proposeOn(frame: AutoFrame | null, accept: boolean): void {
    if (!frame) {
      this.reason = 'no frame yet to propose on';
      this.onChange();
      return;
    }
    this.lastProposeMs = performance.now();
    const outcome = this.proposer.propose(frame.source, frame.width, frame.height, frame);
    if (!outcome) return;
    const wasOn = this.state === 'on';
    if (!accept) this.state = 'proposing';
    this.reason = accept
      ? 'the automatic pairs stopped counting: proposing again'
      : 'looking for lit and shadowed ground…';
    this.onChange();
    const generation = ++this.generation;
    void outcome.then((o) => {
      if (this.disposed || generation !== this.generation) return;
      this.proposalCount++;
      if (accept) this.reproposalCount++;
      if (!o.ok) {
        this.reason = o.error;
        if (!accept) this.state = wasOn ? 'on' : 'idle';
        this.onChange();
        return;
      }
      this.lastWorkerMs = o.workerMs;
      this.lastTotalMs = o.totalMs;
      const found: AutoProposal[] = [];
      o.result.proposals.forEach((p, i) => {
        const rects = o.sampleRectsPx[i];
        if (!rects?.shadow || !rects.lit) return;
        found.push({
          id: `auto-${this.nextPair++}`,
          confidence: p.confidence,
          beta: p.beta,
          shadowOutlinePx: p.shadow.outlinePx,
          litOutlinePx: p.lit.outlinePx,
          shadowRectPx: rects.shadow,
          litRectPx: rects.lit,
          rejected: false,
        });
      });
      if (found.length === 0) {
        this.reason = `no automatic pair: ${o.result.reason}`;
        if (!accept) this.state = wasOn ? 'on' : 'idle';
        this.onChange();
        return;
      }
      this.proposals = found;
      if (accept) {
        this.host.setAutoPairs(found);
        this.state = 'on';
        this.reason = `proposed again: ${found.length} automatic pair${found.length === 1 ? '' : 's'} in use`;
      } else {
        this.state = 'offered';
        this.host.setOffering?.(true);
        this.reason = `${found.length} proposal${found.length === 1 ? '' : 's'}: tap one away, then Accept`;
      }
      this.onChange();
    });
  }

  dispose(): void {
    this.disposed = true;
  }
}
