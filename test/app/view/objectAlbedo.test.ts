/**
 * The app sets the shadow catcher's `casterAlbedo` (the light the object reflects onto the ground
 * in its shadow) from the placed object's materials: the area-weighted mean of base colour ×
 * (1 − metalness), linear (app/src/view/objectAlbedo.ts). Read through `window.lumbra.casterAlbedo()`.
 *
 * Expected values from outside lumbra: for the app's sphere, its material's sRGB colour #d8d8d0
 * decoded by the sRGB transfer function (IEC 61966-2-1); for a picked .glb made here by hand
 * (glTF 2.0: four primitives of known areas, each with its own material, one textured), the
 * factors read back from the file's own JSON — baseColorFactor is linear and metallicFactor
 * defaults to 1 in glTF 2.0 §5.22 — times the embedded texture's mean texel (decoded here by
 * pngjs, sRGB to linear), weighted by the triangles' areas computed here from the file's positions.
 */
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import { APP_VIEWPORT, appPath, waitForApi } from '../appHarness.js';

type Rgb = [number, number, number];

interface Primitive {
  positions: Float32Array;
  indices?: Uint16Array;
  /** A base colour texture (PNG bytes, embedded) with these texture coordinates. */
  texture?: { png: Uint8Array; uv: Float32Array };
  material: { baseColorFactor: [number, number, number, number]; metallicFactor?: number };
}

/** A 2 × 2 PNG of two colours in a checkerboard (no resampling: the texels' mean is exact). */
function checkerPng(): Uint8Array {
  const png = new PNG({ width: 2, height: 2 });
  const colours = [
    [230, 60, 20, 255],
    [40, 120, 200, 255],
  ];
  for (let i = 0; i < 4; i++) png.data.set(colours[(i + (i >> 1)) % 2]!, 4 * i);
  return new Uint8Array(PNG.sync.write(png));
}

// A triangle (area ½), an indexed 2 × 1 quad (area 2), a triangle (area 1) whose material leaves
// metallicFactor out (glTF's default 1: a metal, no diffuse albedo).
const PRIMITIVES: Primitive[] = [
  {
    positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]),
    material: { baseColorFactor: [0.8, 0.2, 0.1, 1], metallicFactor: 0 },
  },
  {
    positions: new Float32Array([0, 0, 1, 2, 0, 1, 2, 1, 1, 0, 1, 1]),
    indices: new Uint16Array([0, 1, 2, 0, 2, 3]),
    material: { baseColorFactor: [0.1, 0.4, 0.9, 1], metallicFactor: 0.5 },
  },
  {
    positions: new Float32Array([0, 0, 2, 2, 0, 2, 0, 0, 3]),
    material: { baseColorFactor: [0.9, 0.9, 0.2, 1] },
  },
  {
    // A textured triangle (area 1.5): its colour is the factor × the texels' linear mean.
    positions: new Float32Array([0, 1, 0, 3, 1, 0, 0, 1, 1]),
    texture: { png: checkerPng(), uv: new Float32Array([0, 0, 1, 0, 0, 1]) },
    material: { baseColorFactor: [0.5, 1, 0.8, 1], metallicFactor: 0 },
  },
];

function padded(bytes: Uint8Array, fill: number): Uint8Array {
  const out = new Uint8Array(Math.ceil(bytes.length / 4) * 4).fill(fill);
  out.set(bytes);
  return out;
}

/** A self-contained GLB (glTF 2.0 §4.4: header, JSON chunk, BIN chunk) of one mesh of `primitives`. */
function glb(primitives: Primitive[]): Buffer {
  const chunks: Uint8Array[] = [];
  const bufferViews: object[] = [];
  const accessors: object[] = [];
  let offset = 0;
  const images: object[] = [];
  const materials: { pbrMetallicRoughness: Record<string, unknown> }[] = primitives.map((p) => ({
    pbrMetallicRoughness: { ...p.material },
  }));
  const view = (bytes: Uint8Array, target: number): number => {
    const aligned = padded(bytes, 0);
    chunks.push(aligned);
    bufferViews.push({
      buffer: 0,
      byteOffset: offset,
      byteLength: bytes.length,
      ...(target ? { target } : {}),
    });
    offset += aligned.length;
    return bufferViews.length - 1;
  };
  const meshPrimitives = primitives.map((p, m) => {
    const min = [0, 1, 2].map((k) => Math.min(...p.positions.filter((_, i) => i % 3 === k)));
    const max = [0, 1, 2].map((k) => Math.max(...p.positions.filter((_, i) => i % 3 === k)));
    accessors.push({
      bufferView: view(new Uint8Array(p.positions.buffer), 34962),
      componentType: 5126,
      count: p.positions.length / 3,
      type: 'VEC3',
      min,
      max,
    });
    const primitive: Record<string, unknown> = {
      attributes: { POSITION: accessors.length - 1 },
      material: m,
    };
    if (p.texture) {
      accessors.push({
        bufferView: view(new Uint8Array(p.texture.uv.buffer), 34962),
        componentType: 5126,
        count: p.texture.uv.length / 2,
        type: 'VEC2',
      });
      (primitive.attributes as Record<string, number>).TEXCOORD_0 = accessors.length - 1;
      images.push({ bufferView: view(p.texture.png, 0), mimeType: 'image/png' });
      materials[m]!.pbrMetallicRoughness.baseColorTexture = { index: images.length - 1 };
    }
    if (p.indices) {
      accessors.push({
        bufferView: view(new Uint8Array(p.indices.buffer), 34963),
        componentType: 5123,
        count: p.indices.length,
        type: 'SCALAR',
      });
      primitive.indices = accessors.length - 1;
    }
    return primitive;
  });
  const bin = new Uint8Array(offset);
  let at = 0;
  for (const chunk of chunks) {
    bin.set(chunk, at);
    at += chunk.length;
  }
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: meshPrimitives }],
    materials,
    ...(images.length > 0 ? { images, textures: images.map((_, i) => ({ source: i })) } : {}),
    accessors,
    bufferViews,
    buffers: [{ byteLength: bin.length }],
  };
  const jsonChunk = padded(new TextEncoder().encode(JSON.stringify(json)), 0x20);
  const total = 12 + 8 + jsonChunk.length + 8 + bin.length;
  const out = Buffer.alloc(total);
  out.writeUInt32LE(0x46546c67, 0); // 'glTF'
  out.writeUInt32LE(2, 4);
  out.writeUInt32LE(total, 8);
  out.writeUInt32LE(jsonChunk.length, 12);
  out.writeUInt32LE(0x4e4f534a, 16); // 'JSON'
  out.set(jsonChunk, 20);
  out.writeUInt32LE(bin.length, 20 + jsonChunk.length);
  out.writeUInt32LE(0x004e4942, 24 + jsonChunk.length); // 'BIN\0'
  out.set(bin, 28 + jsonChunk.length);
  return out;
}

/** What the GLB says, read back from its own JSON chunk and BIN chunk. */
function expectedAlbedo(file: Buffer): Rgb {
  const jsonLength = file.readUInt32LE(12);
  const json = JSON.parse(file.subarray(20, 20 + jsonLength).toString('utf8')) as {
    meshes: { primitives: { attributes: { POSITION: number }; indices?: number; material: number }[] }[];
    materials: {
      pbrMetallicRoughness: {
        baseColorFactor?: number[];
        metallicFactor?: number;
        baseColorTexture?: { index: number };
      };
    }[];
    textures?: { source: number }[];
    images?: { bufferView: number }[];
    accessors: { bufferView: number; count: number }[];
    bufferViews: { byteOffset: number; byteLength: number }[];
  };
  const binStart = 28 + jsonLength;
  const floats = (accessor: number): Float32Array => {
    const a = json.accessors[accessor]!;
    const start = binStart + json.bufferViews[a.bufferView]!.byteOffset;
    return new Float32Array(
      file.buffer.slice(file.byteOffset + start, file.byteOffset + start + a.count * 12),
    );
  };
  const shorts = (accessor: number): Uint16Array => {
    const a = json.accessors[accessor]!;
    const start = binStart + json.bufferViews[a.bufferView]!.byteOffset;
    return new Uint16Array(file.buffer.slice(file.byteOffset + start, file.byteOffset + start + a.count * 2));
  };
  const sum: Rgb = [0, 0, 0];
  let total = 0;
  for (const p of json.meshes[0]!.primitives) {
    const pos = floats(p.attributes.POSITION);
    const order = p.indices === undefined ? [...Array(pos.length / 3).keys()] : [...shorts(p.indices)];
    let area = 0;
    for (let t = 0; t < order.length; t += 3) {
      const [i, j, k] = [order[t]! * 3, order[t + 1]! * 3, order[t + 2]! * 3];
      const u = [pos[j]! - pos[i]!, pos[j + 1]! - pos[i + 1]!, pos[j + 2]! - pos[i + 2]!];
      const v = [pos[k]! - pos[i]!, pos[k + 1]! - pos[i + 1]!, pos[k + 2]! - pos[i + 2]!];
      area +=
        0.5 *
        Math.hypot(
          u[1]! * v[2]! - u[2]! * v[1]!,
          u[2]! * v[0]! - u[0]! * v[2]!,
          u[0]! * v[1]! - u[1]! * v[0]!,
        );
    }
    const pbr = json.materials[p.material]!.pbrMetallicRoughness;
    const colour = [...(pbr.baseColorFactor ?? [1, 1, 1, 1])];
    if (pbr.baseColorTexture) {
      // The image's texels, decoded here from the file's own bytes, sRGB (glTF 2.0 §3.9.2) to linear.
      const image = json.images![json.textures![pbr.baseColorTexture.index]!.source]!;
      const bufferView = json.bufferViews[image.bufferView]!;
      const start = binStart + bufferView.byteOffset;
      const png = PNG.sync.read(file.subarray(start, start + bufferView.byteLength));
      const texels = png.width * png.height;
      for (let c = 0; c < 3; c++) {
        let sum = 0;
        for (let t = 0; t < texels; t++) sum += srgbToLinear(png.data[4 * t + c]!);
        colour[c] = colour[c]! * (sum / texels);
      }
    }
    const diffuse = 1 - (pbr.metallicFactor ?? 1);
    for (let c = 0; c < 3; c++) sum[c] = sum[c]! + area * diffuse * colour[c]!;
    total += area;
  }
  return sum.map((s) => s / total) as Rgb;
}

/** The sRGB transfer function's decode (IEC 61966-2-1), an 8-bit code to linear. */
function srgbToLinear(code: number): number {
  const x = code / 255;
  return x <= 0.04045 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4;
}

describe("the catcher's casterAlbedo follows the placed object", () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    // The loader is imported only when a file is picked: pre-bundled, so that Vite does not
    // discover it then and reload the page (it did, where the dependency scan found no dist/).
    harness = await startBrowserHarness({ extraDependencies: ['three/addons/loaders/GLTFLoader.js'] });
  }, 180_000);
  afterAll(async () => {
    await harness?.close();
  });

  it("is the sphere's colour, then the picked glTF's area-weighted diffuse base colour", async () => {
    const page = await harness.openPage(appPath({ pace: 'every-frame', object: 'sphere' }), APP_VIEWPORT);
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await waitForApi(page, 'api.estimate.count > 0', 120_000);
    const sphere = await page.evaluate(() => window.lumbra!.casterAlbedo());
    const want = [0xd8, 0xd8, 0xd0].map(srgbToLinear);
    expect(sphere).not.toBeNull();
    for (let c = 0; c < 3; c++) expect(sphere![c]).toBeCloseTo(want[c]!, 6);

    const file = glb(PRIMITIVES);
    await page.setInputFiles('#open-gltf', {
      name: 'three-materials.glb',
      mimeType: 'model/gltf-binary',
      buffer: file,
    });
    await page.waitForFunction(
      (before) => {
        const api = window.lumbra!;
        return api.message() !== '' || JSON.stringify(api.casterAlbedo()) !== before;
      },
      JSON.stringify(sphere),
      { timeout: 60_000, polling: 100 },
    );
    expect(await page.evaluate(() => window.lumbra!.message())).toBe('');
    const got = await page.evaluate(() => window.lumbra!.casterAlbedo());
    const expected = expectedAlbedo(file);
    // Red by hand: (0.8·½ + 0.1·½·2 + 0 + 0.5·(lin(230) + lin(40))/2·1.5) / 5, to show the
    // weighting is the one meant.
    const texelRed = (srgbToLinear(230) + srgbToLinear(40)) / 2;
    expect(expected[0]).toBeCloseTo((0.8 * 0.5 + 0.05 * 2 + 0.5 * texelRed * 1.5) / 5, 9);
    expect(got).not.toBeNull();
    for (let c = 0; c < 3; c++) expect(got![c]).toBeCloseTo(expected[c]!, 6);
    expect(errors).toEqual([]);
  }, 240_000);
});
