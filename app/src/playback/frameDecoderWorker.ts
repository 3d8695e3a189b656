/**
 * The frame decoder: a recording's image frames (JPEG, PNG) decoded to 8-bit sRGB RGBA off the
 * page's thread, so that the page only uploads a typed array (texSubImage2D of an ArrayBufferView:
 * one copy into the command buffer; an ImageBitmap upload cost 3× as much main-thread time in
 * bench/sampling.bench.ts). Each request brings the file's blob; the worker decodes it without
 * colour-space conversion or premultiplication (the file's own codes, as the page's own
 * createImageBitmap did), draws it onto an OffscreenCanvas and sends the pixels back, transferred.
 */
import type { DecodeReply, DecodeRequest } from './frameDecoderMessages.js';

/** The worker's global (the app's tsconfig has the DOM's types, not the WebWorker ones). */
const worker = self as unknown as {
  postMessage(message: DecodeReply, transfer: Transferable[]): void;
  onmessage: ((event: MessageEvent<DecodeRequest>) => void) | null;
};

let canvas: OffscreenCanvas | null = null;
let context: OffscreenCanvasRenderingContext2D | null = null;

async function decode(request: DecodeRequest): Promise<DecodeReply> {
  const bitmap = await createImageBitmap(request.blob, {
    colorSpaceConversion: 'none',
    premultiplyAlpha: 'none',
  });
  try {
    const { width, height } = bitmap;
    if (canvas === null || canvas.width !== width || canvas.height !== height) {
      canvas = new OffscreenCanvas(width, height);
      context = canvas.getContext('2d', { willReadFrequently: true, alpha: true });
      if (context === null) throw new Error('no 2D context in the frame decoder');
    }
    context!.clearRect(0, 0, width, height);
    context!.drawImage(bitmap, 0, 0);
    const pixels = context!.getImageData(0, 0, width, height).data;
    return { id: request.id, width, height, pixels: new Uint8Array(pixels.buffer) };
  } finally {
    bitmap.close();
  }
}

worker.onmessage = (event) => {
  const request = event.data;
  decode(request).then(
    (reply) => worker.postMessage(reply, [reply.pixels!.buffer]),
    (error: unknown) =>
      worker.postMessage(
        {
          id: request.id,
          width: 0,
          height: 0,
          pixels: null,
          error: error instanceof Error ? error.message : String(error),
        },
        [],
      ),
  );
};
