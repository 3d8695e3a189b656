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
 * The colour factor only: base colour textures and vertex colours are not read (they would need
 * the image's pixels; a textured glTF counts as its factor, white by default in glTF 2.0).
 * Runs once per object placed (allocation-free but for the traversal), never per frame.
 */
import { Vector3, type BufferAttribute, type Material, type Mesh, type Object3D } from 'three';
import type { Vec3 } from '../../../src/index.js';

interface ColouredMaterial extends Material {
  color: { r: number; g: number; b: number };
  metalness?: number;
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
  const add = (material: Material | undefined, area: number): void => {
    const coloured = material as ColouredMaterial | undefined;
    if (!coloured?.color || !(area > 0)) return;
    const diffuse = 1 - Math.min(1, Math.max(0, coloured.metalness ?? 0));
    r += area * diffuse * coloured.color.r;
    g += area * diffuse * coloured.color.g;
    bl += area * diffuse * coloured.color.b;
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
