/**
 * The shadow casters under one root, mirrored into a private scene of depth-only stand-ins, with
 * the test "did anything move?" that lets the rig bake sky shadows once and re-bake only on change.
 *
 * Every visible `Mesh` with `castShadow` under the root gets a stand-in that shares its geometry
 * (and, for an `InstancedMesh`, its instance matrices), copies its world matrix, and is drawn
 * with a depth material of the caster's shadow side (three.js's rule: a front-sided material
 * casts with its back faces, which keeps lit faces clear of shadow acne). Stand-ins are made when
 * the set of casters changes, not per frame.
 *
 * Plain meshes also get a batch stand-in (an InstancedMesh sharing the geometry) through which
 * the sky atlas draws all its tiles in one instanced draw per caster (see skyShadowAtlas.ts).
 *
 * Limits: a `SkinnedMesh` casts its bind pose; morph targets are ignored; alpha-tested
 * materials cast as opaque.
 */
import {
  BackSide,
  Box3,
  DoubleSide,
  FrontSide,
  InstancedMesh,
  Mesh,
  MeshDepthMaterial,
  Scene,
  Sphere,
  type Material,
  type Object3D,
  type Side,
} from 'three';

/** Stand-ins grow the caster's bounds by this fraction so no caster touches the map's edge. */
const BOUNDS_MARGIN = 0.02;

interface StandIn {
  source: Mesh;
  proxy: Mesh;
  /** For plain meshes: the instanced stand-in of the atlas's batch pass. */
  batchProxy: InstancedMesh | null;
  instanceVersion: number;
}

/** Most tiles one batch draws: every tile of the largest atlas. */
export const MAX_BATCH_TILES = 256;

const box = new Box3();
const meshBox = new Box3();

export class ShadowCasterSet {
  /** The stand-ins; render it with a shadow camera. */
  readonly scene = new Scene();
  /** The batch stand-ins (plain meshes only); see `batchable`. */
  readonly batchScene = new Scene();
  /** Bounding sphere of the casters, world frame; radius 0 when there are none. */
  readonly boundsWorld = new Sphere();
  /** Bounding box of the casters, world frame (axis-aligned); empty when there are none. */
  readonly boxWorld = new Box3();
  private readonly standIns: StandIn[] = [];
  private readonly depthMaterials: Record<Side, MeshDepthMaterial>;
  private visited = 0;
  private changed = false;
  private readonly visit = (object: Object3D): void => this.visitObject(object);

  constructor() {
    for (const scene of [this.scene, this.batchScene]) {
      scene.matrixWorldAutoUpdate = false;
      scene.matrixAutoUpdate = false;
    }
    const depth = (side: Side): MeshDepthMaterial => {
      const material = new MeshDepthMaterial({ side });
      material.colorWrite = false; // the maps are depth attachments; the colour buffer is unused
      return material;
    };
    this.depthMaterials = {
      [FrontSide]: depth(FrontSide),
      [BackSide]: depth(BackSide),
      [DoubleSide]: depth(DoubleSide),
    } as Record<Side, MeshDepthMaterial>;
  }

  /** Number of casters. */
  get count(): number {
    return this.standIns.length;
  }

  /** True when every caster has a batch stand-in (no InstancedMesh casters). */
  get batchable(): boolean {
    for (let i = 0; i < this.standIns.length; i++) if (!this.standIns[i]!.batchProxy) return false;
    return true;
  }

  /**
   * Readies the batch stand-ins for one instanced draw of `instances` tiles, each with the
   * material `materials[its shadow side]`.
   */
  prepareBatch(instances: number, materials: Record<Side, Material>): void {
    for (let i = 0; i < this.standIns.length; i++) {
      const standIn = this.standIns[i]!;
      const batch = standIn.batchProxy;
      if (!batch) continue;
      batch.count = instances;
      const material = materials[shadowSide(standIn.source.material)];
      if (batch.material !== material) batch.material = material;
    }
  }

  /**
   * Brings the stand-ins up to date with the casters under `root` (null: none) and returns true
   * when anything that moves a shadow changed: a caster added or removed, moved, or its
   * geometry or instance matrices replaced. Allocates only when the set of casters changes.
   */
  sync(root: Object3D | null): boolean {
    this.visited = 0;
    this.changed = false;
    if (root) {
      root.updateWorldMatrix(true, true);
      root.traverseVisible(this.visit);
    }
    while (this.standIns.length > this.visited) {
      this.removeStandIn(this.standIns.pop()!);
      this.changed = true;
    }
    if (this.changed) this.computeBounds();
    return this.changed;
  }

  dispose(): void {
    for (const standIn of this.standIns) this.removeStandIn(standIn);
    this.standIns.length = 0;
    for (const material of Object.values(this.depthMaterials)) material.dispose();
  }

  private visitObject(object: Object3D): void {
    const mesh = object as Mesh;
    if (mesh.isMesh !== true || !object.castShadow) return;
    const index = this.visited++;
    let standIn = this.standIns[index];
    if (
      !standIn ||
      standIn.source !== mesh ||
      (standIn.proxy as InstancedMesh).isInstancedMesh !== (mesh as InstancedMesh).isInstancedMesh
    ) {
      if (standIn) this.removeStandIn(standIn);
      standIn = {
        source: mesh,
        proxy: this.makeProxy(mesh),
        batchProxy: this.makeBatchProxy(mesh),
        instanceVersion: -1,
      };
      this.standIns[index] = standIn;
      this.scene.add(standIn.proxy);
      if (standIn.batchProxy) this.batchScene.add(standIn.batchProxy);
      this.changed = true;
    }
    const proxy = standIn.proxy;
    const depthMaterial = this.depthMaterials[shadowSide(mesh.material)];
    if (proxy.material !== depthMaterial) proxy.material = depthMaterial;
    if (proxy.geometry !== mesh.geometry) {
      proxy.geometry = mesh.geometry;
      if (standIn.batchProxy) standIn.batchProxy.geometry = mesh.geometry;
      this.changed = true;
    }
    if (!proxy.matrixWorld.equals(mesh.matrixWorld)) {
      proxy.matrixWorld.copy(mesh.matrixWorld);
      standIn.batchProxy?.matrixWorld.copy(mesh.matrixWorld);
      this.changed = true;
    }
    const instanced = mesh as InstancedMesh;
    if (instanced.isInstancedMesh === true) {
      const proxyInstanced = proxy as InstancedMesh;
      proxyInstanced.instanceMatrix = instanced.instanceMatrix;
      if (
        proxyInstanced.count !== instanced.count ||
        standIn.instanceVersion !== instanced.instanceMatrix.version
      ) {
        proxyInstanced.count = instanced.count;
        standIn.instanceVersion = instanced.instanceMatrix.version;
        proxyInstanced.boundingBox = null;
        proxyInstanced.boundingSphere = null;
        this.changed = true;
      }
    }
  }

  private makeProxy(source: Mesh): Mesh {
    const material = this.depthMaterials[shadowSide(source.material)];
    const instanced = source as InstancedMesh;
    const proxy =
      instanced.isInstancedMesh === true
        ? new InstancedMesh(source.geometry, material, 0)
        : new Mesh(source.geometry, material);
    proxy.matrixAutoUpdate = false;
    proxy.matrixWorldAutoUpdate = false;
    return proxy;
  }

  /** A plain mesh's batch stand-in: instanced over tiles, not over the caster's own instances. */
  private makeBatchProxy(source: Mesh): InstancedMesh | null {
    if ((source as InstancedMesh).isInstancedMesh === true) return null;
    const batch = new InstancedMesh(source.geometry, this.depthMaterials[BackSide], MAX_BATCH_TILES);
    batch.count = 0;
    batch.frustumCulled = false; // the batch shader places every instance in its own tile
    batch.matrixAutoUpdate = false;
    batch.matrixWorldAutoUpdate = false;
    batch.matrixWorld.copy(source.matrixWorld);
    return batch;
  }

  private removeStandIn(standIn: StandIn): void {
    this.scene.remove(standIn.proxy);
    if (standIn.batchProxy) {
      this.batchScene.remove(standIn.batchProxy);
      standIn.batchProxy.dispose(); // frees its own instance-matrix buffer, not the shared geometry
    }
  }

  private computeBounds(): void {
    box.makeEmpty();
    for (const { proxy } of this.standIns) {
      const instanced = proxy as InstancedMesh;
      if (instanced.isInstancedMesh === true) {
        if (instanced.count === 0) continue;
        if (!instanced.boundingBox) instanced.computeBoundingBox();
        meshBox.copy(instanced.boundingBox!);
      } else {
        if (!proxy.geometry.boundingBox) proxy.geometry.computeBoundingBox();
        meshBox.copy(proxy.geometry.boundingBox!);
      }
      box.union(meshBox.applyMatrix4(proxy.matrixWorld));
    }
    this.boxWorld.copy(box);
    if (box.isEmpty()) {
      this.boundsWorld.center.set(0, 0, 0);
      this.boundsWorld.radius = 0;
      return;
    }
    box.getBoundingSphere(this.boundsWorld);
    this.boundsWorld.radius = Math.max(this.boundsWorld.radius * (1 + BOUNDS_MARGIN), 1e-6);
  }
}

/** three.js's shadow side: the material's `shadowSide`, else the opposite of a one-sided `side`. */
function shadowSide(material: Material | Material[]): Side {
  const first = Array.isArray(material) ? material[0] : material;
  if (!first) return BackSide;
  if (first.shadowSide !== null && first.shadowSide !== undefined) return first.shadowSide;
  return first.side === DoubleSide ? DoubleSide : first.side === BackSide ? FrontSide : BackSide;
}
