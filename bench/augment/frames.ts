/**
 * File and pixel helpers shared by the augmentation benchmark's scripts (run.ts, fig3.ts,
 * shadowBreakdown.ts): the render cache's float32 images, the frames' 8-bit RGBA, and one
 * augmentation drawn by the page.
 */
import { readFileSync } from 'node:fs';
import sharp from 'sharp';
import type { Page } from 'playwright-core';
import type { Rgb } from '../../src/radiometry/rgb.js';
import type { AugmentArgs, AugmentPageScenarios, PageObject } from './augmentPage.js';

/** augment.json of one rendered scene (bench/scenes/lumbra_scenes/augment.py). */
export interface AugmentMeta {
  scene: string;
  width: number;
  height: number;
  ground_material: string;
  ground_albedo: Rgb;
  sun_apparent_zenith_deg: number;
  render: Record<string, number | string>;
  objects: {
    name: string;
    radius_m: number;
    albedo: Rgb;
    roughness: number;
    metalness: number;
    model: 'lambert' | 'standard';
    center: Rgb;
    mask: string;
    shadow_mask: string;
    sun: string;
    sky: string;
  }[];
  free: { sun: string; sky: string };
}

/** A rendered object as the page draws it: the same material, in the page's field names. */
export function pageObjectOf(object: AugmentMeta['objects'][number]): PageObject {
  return {
    center: object.center,
    radiusM: object.radius_m,
    albedo: object.albedo,
    roughness: object.roughness,
    metalness: object.metalness,
    model: object.model,
  };
}

export const luminance = (c: Readonly<Rgb>): number => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];

export function readF32(file: string, count: number): Float32Array {
  const bytes = readFileSync(file);
  if (bytes.byteLength !== count * 4)
    throw new RangeError(`${file}: ${bytes.byteLength} bytes, expected ${count * 4}`);
  return new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
}

/** sun·E_sun + sky·E_sky per channel: the scene in the frame's camera units, noise-free (linearity). */
export function combine(
  sun: Float32Array,
  sky: Float32Array,
  eSun: Readonly<Rgb>,
  eSky: Readonly<Rgb>,
): Float32Array {
  const out = new Float32Array(sun.length);
  for (let i = 0; i < sun.length; i++) out[i] = sun[i]! * eSun[i % 3]! + sky[i]! * eSky[i % 3]!;
  return out;
}

/** A frame file's 8-bit sRGB RGBA, rows top to bottom (sharp: libjpeg-turbo/libpng, as the command line). */
export async function rgba8(file: string): Promise<{ data: Uint8Array; width: number; height: number }> {
  const { data, info } = await sharp(file).ensureAlpha().raw().toBuffer({ resolveWithObject: true });
  return {
    data: new Uint8Array(data.buffer, data.byteOffset, data.byteLength),
    width: info.width,
    height: info.height,
  };
}

export function flipRows(rgba: Uint8Array, width: number, height: number): Uint8Array {
  const out = new Uint8Array(rgba.length);
  const row = 4 * width;
  for (let y = 0; y < height; y++) out.set(rgba.subarray(y * row, (y + 1) * row), (height - 1 - y) * row);
  return out;
}

/** The page's composite, 8-bit sRGB RGBA, rows top to bottom. */
export async function augment(page: Page, args: AugmentArgs): Promise<Uint8Array> {
  const base64 = await page.evaluate(
    (a) => (window as unknown as { scenarios: AugmentPageScenarios }).scenarios.augment(a),
    args,
  );
  const bottomUp = new Uint8Array(Buffer.from(base64, 'base64'));
  return flipRows(bottomUp, args.width, args.height);
}
