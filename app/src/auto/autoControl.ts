/**
 * The Auto control on the page: the **Auto** and **Accept** buttons, the proposals' overlay, the
 * worker and the controller (autoPairs.ts), and `window.lumbra.auto`. One per app, lent to whichever
 * mode runs: a mode that offers Auto implements `AutoHost` (`AppMode.auto`).
 */
import type { DaylightEstimate, PixelRect } from '../../../src/index.js';
import { AutoPairs, type AutoFrame, type AutoHost, type AutoState } from './autoPairs.js';
import { PairProposer } from './pairProposer.js';
import { ProposalOverlay } from './proposalOverlay.js';

/** `window.lumbra.auto`: Auto's state, updated in place, and its buttons as functions. */
export interface LumbraAutoApi {
  state: AutoState;
  reason: string;
  /**
   * The proposals offered or in use: id ('auto-N'), confidence, tapped away or not, and the
   * rectangles each side is measured on (frame pixels; the accepted patches are cast from them).
   */
  proposals: {
    id: string;
    confidence: number;
    rejected: boolean;
    shadowRectPx: PixelRect;
    litRectPx: PixelRect;
  }[];
  /** Proposals made, and how many Auto made itself after its pairs stopped counting. */
  proposalCount: number;
  reproposalCount: number;
  /** The last proposal: ms in the worker, and from the request to the result. */
  lastWorkerMs: number;
  lastTotalMs: number;
  /** The Auto button, the Accept button, a tap on proposal `id`, Auto off. */
  start(): void;
  accept(): void;
  toggle(id: string): void;
  stop(): void;
}

export class AutoControl {
  readonly api: LumbraAutoApi;
  private readonly proposer = new PairProposer();
  private readonly overlay: ProposalOverlay;
  private readonly pairs: AutoPairs;
  private host: AutoHost | null = null;
  private resetting = false;
  private frameWidth = 0;
  private frameHeight = 0;

  constructor(
    private readonly autoButton: HTMLButtonElement,
    private readonly acceptButton: HTMLButtonElement,
    overlayParent: HTMLElement,
    private readonly hint: (text: string) => void,
  ) {
    this.overlay = new ProposalOverlay(overlayParent, (id) => this.pairs.toggle(id));
    const delegate: AutoHost = {
      autoFrame: () => {
        const frame = this.host?.autoFrame() ?? null;
        const keepSize = (f: AutoFrame | null): AutoFrame | null => {
          if (f) {
            this.frameWidth = f.width;
            this.frameHeight = f.height;
          }
          return f;
        };
        return frame instanceof Promise ? frame.then(keepSize) : keepSize(frame);
      },
      setAutoPairs: (pairs) => this.host?.setAutoPairs(pairs),
      setOffering: (offering) => this.host?.setOffering?.(offering),
    };
    this.pairs = new AutoPairs(delegate, this.proposer, () => this.changed());
    this.api = {
      state: 'idle',
      reason: this.pairs.reason,
      proposals: [],
      proposalCount: 0,
      reproposalCount: 0,
      lastWorkerMs: 0,
      lastTotalMs: 0,
      start: () => this.pairs.start(),
      accept: () => this.pairs.accept(),
      toggle: (id: string) => this.pairs.toggle(id),
      stop: () => this.pairs.stop(),
    };
    autoButton.addEventListener('click', () =>
      this.pairs.state === 'on' ? this.pairs.stop() : this.pairs.start(),
    );
    acceptButton.addEventListener('click', () => this.pairs.accept());
    this.changed();
  }

  /** The mode now running (null: none offers Auto); its placement of the frame on the page. */
  setHost(host: AutoHost | null, placement: () => DOMRect): void {
    this.host = host;
    this.resetting = true; // the new mode's own hint stays
    this.pairs.reset();
    this.resetting = false;
    this.overlay.setPlacement(placement);
    this.autoButton.hidden = host === null;
  }

  /** After each estimate (no allocation). */
  observe(estimate: Readonly<DaylightEstimate>, nowMs: number): void {
    this.pairs.observe(estimate, nowMs);
  }

  /** On a state change only (allocates): the page API, the buttons, the overlay. */
  private changed(): void {
    const { pairs, api } = this;
    api.state = pairs.state;
    api.reason = pairs.reason;
    api.proposals = pairs.proposals.map((p) => ({
      id: p.id,
      confidence: p.confidence,
      rejected: p.rejected,
      shadowRectPx: { ...p.shadowRectPx },
      litRectPx: { ...p.litRectPx },
    }));
    api.proposalCount = pairs.proposalCount;
    api.reproposalCount = pairs.reproposalCount;
    api.lastWorkerMs = pairs.lastWorkerMs;
    api.lastTotalMs = pairs.lastTotalMs;
    this.autoButton.textContent =
      pairs.state === 'on' ? 'Auto off' : pairs.state === 'proposing' ? 'Auto…' : 'Auto';
    this.autoButton.disabled = pairs.state === 'proposing';
    this.autoButton.title = pairs.reason;
    this.acceptButton.hidden = pairs.state !== 'offered';
    if (this.host && !this.resetting) this.hint(`Auto: ${pairs.reason}.`);
    if (pairs.state === 'offered') this.overlay.show(pairs.proposals, this.frameWidth, this.frameHeight);
    else this.overlay.hide();
  }

  dispose(): void {
    this.pairs.dispose();
    this.proposer.dispose();
    this.overlay.dispose();
  }
}
