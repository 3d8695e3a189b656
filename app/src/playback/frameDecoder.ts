/**
 * The page's side of the frame decoder (frameDecoderWorker.ts): `decode(blob)` resolves with the
 * frame's RGBA8 pixels, decoded in the worker. Requests run in the worker's order; a failed
 * decode rejects with the worker's message, a broken worker rejects every request.
 */
import type { DecodeReply } from './frameDecoderMessages.js';

export interface DecodedFrame {
  width: number;
  height: number;
  pixels: Uint8Array;
}

export class FrameDecoder {
  private readonly worker: Worker;
  private readonly waiting = new Map<number, { resolve(f: DecodedFrame): void; reject(e: Error): void }>();
  private nextId = 0;
  private broken = '';

  constructor() {
    this.worker = new Worker(new URL('./frameDecoderWorker.ts', import.meta.url), { type: 'module' });
    this.worker.onmessage = (event: MessageEvent<DecodeReply>) => {
      const { id, width, height, pixels, error } = event.data;
      const waiting = this.waiting.get(id);
      if (!waiting) return;
      this.waiting.delete(id);
      if (pixels) waiting.resolve({ width, height, pixels });
      else waiting.reject(new Error(error ?? 'the frame could not be decoded'));
    };
    this.worker.onerror = (event) => {
      event.preventDefault();
      this.broken = `the frame decoder failed (${event.message || 'no message'})`;
      for (const w of this.waiting.values()) w.reject(new Error(this.broken));
      this.waiting.clear();
    };
  }

  decode(blob: Blob): Promise<DecodedFrame> {
    if (this.broken) return Promise.reject(new Error(this.broken));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ id, blob });
    });
  }

  dispose(): void {
    this.worker.terminate();
    for (const w of this.waiting.values()) w.reject(new Error('closed'));
    this.waiting.clear();
  }
}
