/**
 * The paper's Fig. 5 regenerated (docs/images/augment-fig5.png): per virtual object, the same
 * crop of one view — Mitsuba's path-traced object, lumbra's augmentations of the object-free frame
 * (today's defaults; with groundAlbedo, groundBounce and the DaylightEnvironment), the typical
 * three.js set-up — enlarged 2× with nearest neighbours so the pixels stay the pixels scored.
 */
import sharp from 'sharp';
import { linearToSrgb } from '../../src/radiometry/srgb.js';
import type { Regions } from './score.js';

export interface FigurePanel {
  /** The figure's row (an object, or for Fig. 3 the light). */
  object: string;
  /** The figure's column. */
  label: string;
  /** 8-bit sRGB RGBA rows top to bottom (a composite), or … */
  rgba?: Uint8Array;
  /** … linear H×W×3 (the truth), clipped and encoded here. */
  linear?: Float32Array;
  width: number;
  height: number;
  center: readonly number[];
  region: Regions;
}

/** Fig. 5's columns, left to right. */
export const FIG5_ORDER: readonly string[] = ['Mitsuba', 'lumbra today', 'lumbra + ground', 'three.js'];
const SCALE = 2;
const GAP = 4;

function rgbOf(panel: FigurePanel): Buffer {
  const n = panel.width * panel.height;
  const out = Buffer.alloc(3 * n);
  for (let p = 0; p < n; p++)
    for (let c = 0; c < 3; c++)
      out[3 * p + c] = panel.rgba
        ? panel.rgba[4 * p + c]!
        : Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, panel.linear![3 * p + c]!))));
  return out;
}

/** The box round the object and its shadow region, padded, same for every panel of one object. */
function cropBox(
  region: Regions,
  width: number,
  height: number,
): { left: number; top: number; w: number; h: number } {
  let x0 = width;
  let y0 = height;
  let x1 = 0;
  let y1 = 0;
  for (let p = 0; p < region.object.length; p++) {
    if (!region.object[p] && !region.shadow[p]) continue;
    const x = p % width;
    const y = (p - x) / width;
    x0 = Math.min(x0, x);
    y0 = Math.min(y0, y);
    x1 = Math.max(x1, x);
    y1 = Math.max(y1, y);
  }
  const pad = 12;
  const left = Math.max(0, x0 - pad);
  const top = Math.max(0, y0 - pad);
  return { left, top, w: Math.min(width, x1 + pad + 1) - left, h: Math.min(height, y1 + pad + 1) - top };
}

/** Rows by `object` (first seen first), columns in `order`; each row cropped round the first column's object and shadow. */
export async function writeFigure(
  panels: FigurePanel[],
  file: string,
  order: readonly string[] = FIG5_ORDER,
): Promise<string> {
  const objects = [...new Set(panels.map((p) => p.object))];
  const tiles: { input: Buffer; left: number; top: number }[] = [];
  let y = 0;
  let widthPx = 0;
  for (const object of objects) {
    const mine = order
      .map((label) => panels.find((p) => p.object === object && p.label === label))
      .filter((p): p is FigurePanel => p !== undefined);
    const truth = mine[0]!;
    const box = cropBox(truth.region, truth.width, truth.height);
    let x = 0;
    for (const panel of mine) {
      const input = await sharp(rgbOf(panel), {
        raw: { width: panel.width, height: panel.height, channels: 3 },
      })
        .extract({ left: box.left, top: box.top, width: box.w, height: box.h })
        .resize(box.w * SCALE, box.h * SCALE, { kernel: 'nearest' })
        .png()
        .toBuffer();
      tiles.push({ input, left: x, top: y });
      x += box.w * SCALE + GAP;
    }
    widthPx = Math.max(widthPx, x - GAP);
    y += box.h * SCALE + GAP;
  }
  await sharp({
    create: { width: widthPx, height: y - GAP, channels: 3, background: { r: 255, g: 255, b: 255 } },
  })
    .composite(tiles)
    .png()
    .toFile(file);
  return file;
}
