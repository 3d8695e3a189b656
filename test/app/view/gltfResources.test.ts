/**
 * A picked glTF binary (.glb) may load only what it embeds (issue 12, item 7: GLTFLoader fetched
 * the external URIs a picked .glb named). GLBs made here by hand (glTF 2.0 §4.4: a 12-byte header,
 * a JSON chunk, a BIN chunk): one self-contained with a PNG texture in its buffer, and ones naming
 * an image on another origin, a buffer beside the file, an image by a relative path. The first
 * loads; the others are refused with the URI named, nothing is requested, and playback goes on.
 */
import { PNG } from 'pngjs';
import type { Request } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import { APP_VIEWPORT, appPath, waitForApi } from '../appHarness.js';

function padded(bytes: Uint8Array, fill: number): Uint8Array {
  const out = new Uint8Array(Math.ceil(bytes.length / 4) * 4).fill(fill);
  out.set(bytes);
  return out;
}

/** A GLB of one triangle whose material's base colour texture is `image` (a uri, or embedded PNG bytes). */
function glb(options: { image: { uri: string } | { png: Uint8Array }; bufferUri?: string }): Buffer {
  const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
  const uv = new Float32Array([0, 0, 1, 0, 0, 1]);
  const geometry = new Uint8Array(positions.byteLength + uv.byteLength);
  geometry.set(new Uint8Array(positions.buffer), 0);
  geometry.set(new Uint8Array(uv.buffer), positions.byteLength);
  const png = 'png' in options.image ? padded(options.image.png, 0) : new Uint8Array(0);
  const bin = new Uint8Array(geometry.length + png.length);
  bin.set(geometry, 0);
  bin.set(png, geometry.length);
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, TEXCOORD_0: 1 }, material: 0 }] }],
    materials: [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }],
    textures: [{ source: 0 }],
    images: [
      'png' in options.image
        ? { bufferView: 2, mimeType: 'image/png' }
        : { uri: options.image.uri, mimeType: 'image/png' },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] },
      { bufferView: 1, componentType: 5126, count: 3, type: 'VEC2' },
    ],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: positions.byteLength },
      { buffer: 0, byteOffset: positions.byteLength, byteLength: uv.byteLength },
      ...('png' in options.image
        ? [{ buffer: 0, byteOffset: geometry.length, byteLength: options.image.png.length }]
        : []),
    ],
    buffers: [
      options.bufferUri === undefined
        ? { byteLength: bin.length }
        : { byteLength: bin.length, uri: options.bufferUri },
    ],
  };
  const jsonChunk = padded(new TextEncoder().encode(JSON.stringify(json)), 0x20);
  const withBin = options.bufferUri === undefined;
  const total = 12 + 8 + jsonChunk.length + (withBin ? 8 + bin.length : 0);
  const out = Buffer.alloc(total);
  out.writeUInt32LE(0x46546c67, 0); // 'glTF'
  out.writeUInt32LE(2, 4);
  out.writeUInt32LE(total, 8);
  out.writeUInt32LE(jsonChunk.length, 12);
  out.writeUInt32LE(0x4e4f534a, 16); // 'JSON'
  out.set(jsonChunk, 20);
  if (withBin) {
    const at = 20 + jsonChunk.length;
    out.writeUInt32LE(bin.length, at);
    out.writeUInt32LE(0x004e4942, at + 4); // 'BIN\0'
    out.set(bin, at + 8);
  }
  return out;
}

function redPng(): Uint8Array {
  const png = new PNG({ width: 2, height: 2 });
  for (let i = 0; i < png.data.length; i += 4) png.data.set([220, 40, 40, 255], i);
  return new Uint8Array(PNG.sync.write(png));
}

describe('a picked glTF', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    // As in objectAlbedo.test.ts: the loader is imported only when a file is picked, so it is
    // pre-bundled, lest Vite discover it mid-test and reload the page (where no dist/ exists).
    harness = await startBrowserHarness({ extraDependencies: ['three/addons/loaders/GLTFLoader.js'] });
  }, 180_000);
  afterAll(async () => {
    await harness?.close();
  });

  async function pick(name: string, bytes: Buffer) {
    const page = await harness.openPage(appPath({ pace: 'every-frame' }), APP_VIEWPORT);
    const requests: string[] = [];
    const errors: string[] = [];
    page.on('request', (r: Request) => requests.push(r.url()));
    page.on('pageerror', (e) => errors.push(e.message));
    await waitForApi(page, 'api.estimate.count > 0', 120_000);
    const geometriesBefore = await page.evaluate(() => window.lumbra!.stats().geometries);
    await page.setInputFiles('#open-gltf', { name, mimeType: 'model/gltf-binary', buffer: bytes });
    await page.waitForFunction(
      (before) => window.lumbra!.message() !== '' || window.lumbra!.stats().geometries !== before,
      geometriesBefore,
      { timeout: 60_000, polling: 100 },
    );
    const message = await page.evaluate(() => window.lumbra!.message());
    const count = await page.evaluate(() => window.lumbra!.estimate.count);
    await waitForApi(page, `api.estimate.count > ${count}`, 60_000); // playback goes on
    return { message, requests, errors };
  }

  it('loads a self-contained .glb with its texture embedded', async () => {
    const { message, errors } = await pick('embedded.glb', glb({ image: { png: redPng() } }));
    expect(message).toBe('');
    expect(errors).toEqual([]);
  }, 240_000);

  it.each([
    [
      'an image on another origin',
      { image: { uri: 'http://127.0.0.2:9/texture.png' } },
      'http://127.0.0.2:9/texture.png',
    ],
    ['a buffer beside the file', { image: { png: redPng() }, bufferUri: 'model.bin' }, 'model.bin'],
    [
      'an image by a path that climbs out',
      { image: { uri: '../../private/secret.png' } },
      '../../private/secret.png',
    ],
  ])(
    'refuses a .glb naming %s, fetching nothing',
    async (_what, options, uri) => {
      const { message, requests, errors } = await pick('external.glb', glb(options));
      expect(message).toContain('external.glb could not be loaded: it refers to 1 external file');
      expect(message).toContain(JSON.stringify(uri));
      const name = uri.slice(uri.lastIndexOf('/') + 1);
      expect(requests.filter((u) => u.includes(name))).toEqual([]);
      expect(errors).toEqual([]);
    },
    240_000,
  );
});
