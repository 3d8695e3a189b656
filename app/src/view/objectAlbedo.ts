/**
 * The placed object's diffuse albedo, for the shadow catcher's bounce light (`ShadowCatcher`'s
 * `casterAlbedo`: the light the object reflects onto the ground where it hides the sky,
 * docs/rendering.md "Bounce light"): the mean over the object's surface of each material's base
 * colour × (1 − metalness), linear r, g, b.
 *
 * Area-weighted, not a plain mean over meshes or materials: what the ground sees of the object is
 * its surface, so each material counts by the area it covers. The apple is three meshes, but its
 * skin is nearly all of its surface; a count-weighted mean would give the stem and the leaf two
 * thirds of the say. × (1 − metalness): the catcher's term is Lambertian, and a metal's base
 * colour is its specular colour, not a diffuse albedo (the same rule as bench/augment's rows).
 *
 * A base colour texture (`map`) counts by the mean of its texels, decoded to linear (an sRGB
 * texture by the sRGB transfer function), times the colour factor: the texels' mean, not the
 * surface's (the UV mapping's stretch is not weighted), read from a copy at most
 * TEXTURE_SAMPLE_SIZE_PX wide (the browser's downscale averages sRGB codes: a small bias on
 * textures of strong contrast). Vertex colours are not read.
 * Runs once per object placed (a small canvas, made once), never per frame.
 */
import {
  SRGBColorSpace,
  Vector3,
  type BufferAttribute,
  type Material,
  type Mesh,
  type Object3D,
  type Texture,
} from 'three';
import type { Vec3 } from '../../../src/index.js';

interface ColouredMaterial extends Material {
  color: { r: number; g: number; b: number };
  metalness?: number;
  map?: Texture | null;
}

/** Textures are averaged from a copy at most this many pixels on a side. */
export const TEXTURE_SAMPLE_SIZE_PX = 64;

let sampleContext: OffscreenCanvasRenderingContext2D | null = null;

function srgbToLinear(code: number): number {
  const x = code / 255;
  return x <= 0.04045 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4;
}

/**
 * The mean linear colour of `texture`'s image into `target`, or false when it has no image
 * that a 2D canvas can draw (then the texture is left out: the factor alone counts).
 */
function textureMean(texture: Texture, target: Vec3): boolean {
  const image = texture.image as CanvasImageSource & { width?: number; height?: number };
  const width = image?.width ?? 0;
  const height = image?.height ?? 0;
  if (!(width > 0 && height > 0) || typeof OffscreenCanvas === 'undefined') return false;
  const scale = Math.min(1, TEXTURE_SAMPLE_SIZE_PX / Math.max(width, height));
  const w = Math.max(1, Math.round(width * scale));
  const h = Math.max(1, Math.round(height * scale));
  sampleContext ??= new OffscreenCanvas(TEXTURE_SAMPLE_SIZE_PX, TEXTURE_SAMPLE_SIZE_PX).getContext('2d', {
    willReadFrequently: true,
  });
  if (!sampleContext) return false;
  let pixels: Uint8ClampedArray;
  try {
    sampleContext.clearRect(0, 0, TEXTURE_SAMPLE_SIZE_PX, TEXTURE_SAMPLE_SIZE_PX);
    sampleContext.drawImage(image, 0, 0, w, h);
    pixels = sampleContext.getImageData(0, 0, w, h).data;
  } catch {
    return false; // not drawable (a compressed or data texture), or cross-origin
  }
  const decode = texture.colorSpace === SRGBColorSpace ? srgbToLinear : (code: number) => code / 255;
  let r = 0;
  let g = 0;
  let b = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    r += decode(pixels[i]!);
    g += decode(pixels[i + 1]!);
    b += decode(pixels[i + 2]!);
  }
  const n = pixels.length / 4;
  target[0] = r / n;
  target[1] = g / n;
  target[2] = b / n;
  return true;
}

const a = new Vector3();
const b = new Vector3();
const c = new Vector3();

/** Area of triangle (i, j, k) of `position`, world units² through `mesh.matrixWorld`. */
function triangleArea(mesh: Mesh, position: BufferAttribute, i: number, j: number, k: number): number {
  a.fromBufferAttribute(position, i).applyMatrix4(mesh.matrixWorld);
  b.fromBufferAttribute(position, j).applyMatrix4(mesh.matrixWorld);
  c.fromBufferAttribute(position, k).applyMatrix4(mesh.matrixWorld);
  return 0.5 * b.sub(a).cross(c.sub(a)).length();
}

/** Summed triangle area of `mesh`'s index range [start, start + count) (vertex range if unindexed). */
function rangeArea(mesh: Mesh, start: number, count: number): number {
  const position = mesh.geometry.getAttribute('position') as BufferAttribute | undefined;
  if (!position) return 0;
  const index = mesh.geometry.getIndex();
  const end = Math.min(start + count, index ? index.count : position.count);
  let area = 0;
  for (let t = start; t + 2 < end; t += 3)
    area += index
      ? triangleArea(mesh, position, index.getX(t), index.getX(t + 1), index.getX(t + 2))
      : triangleArea(mesh, position, t, t + 1, t + 2);
  return area;
}

/**
 * Writes the area-weighted diffuse albedo of the visible meshes under `root` into `target` and
 * returns it, each channel in [0, 1]; null (target untouched) when no mesh has a coloured
 * material or any area.
 */
export function meanDiffuseAlbedo(root: Object3D, target: Vec3): Vec3 | null {
  root.updateWorldMatrix(true, true);
  let r = 0;
  let g = 0;
  let bl = 0;
  let total = 0;
  const means = new Map<Texture, Vec3 | null>(); // each texture read once
  const add = (material: Material | undefined, area: number): void => {
    const coloured = material as ColouredMaterial | undefined;
    if (!coloured?.color || !(area > 0)) return;
    const diffuse = 1 - Math.min(1, Math.max(0, coloured.metalness ?? 0));
    let texel: Vec3 | null = null;
    if (coloured.map) {
      if (!means.has(coloured.map)) {
        const mean: Vec3 = [1, 1, 1];
        means.set(coloured.map, textureMean(coloured.map, mean) ? mean : null);
      }
      texel = means.get(coloured.map)!;
    }
    r += area * diffuse * coloured.color.r * (texel ? texel[0] : 1);
    g += area * diffuse * coloured.color.g * (texel ? texel[1] : 1);
    bl += area * diffuse * coloured.color.b * (texel ? texel[2] : 1);
    total += area;
  };
  root.traverseVisible((object) => {
    const mesh = object as Mesh;
    if (!mesh.isMesh) return;
    const instances = (mesh as { count?: number }).count ?? 1; // InstancedMesh: each instance
    const all = mesh.geometry.getIndex()?.count ?? mesh.geometry.getAttribute('position')?.count ?? 0;
    if (Array.isArray(mesh.material)) {
      for (const group of mesh.geometry.groups)
        add(mesh.material[group.materialIndex ?? 0], instances * rangeArea(mesh, group.start, group.count));
    } else {
      add(mesh.material, instances * rangeArea(mesh, 0, all));
    }
  });
  if (!(total > 0)) return null;
  target[0] = Math.min(1, Math.max(0, r / total));
  target[1] = Math.min(1, Math.max(0, g / total));
  target[2] = Math.min(1, Math.max(0, bl / total));
  return target;
}
