/**
 * Auto in AR (app/src/auto): the camera image can only be read inside an XR frame, so a proposal
 * asks for the next one (`autoFrame` returns a promise, kept until then); that frame's image is read
 * back once (its own XrCameraReadout: one readPixels, only when Auto asks), with the view's pose,
 * its intrinsics and the hit-tested ground plane. Accepted proposals are cast through that same
 * camera onto that plane (autoPatches.ts) and become discs like tapped ones, each anchored at its
 * centre by `XRFrame.createAnchor` in the next XR frame (anchors need one), else kept fixed.
 * The detected planes (xrPlanes.ts, the ones that give the patches their V) go with the frame:
 * what the camera sees of a wall, a table or a box there is not proposed as ground.
 */
import type { CameraIntrinsics, RecordingPlane, Vec3 } from '../../../src/index.js';
import type { WorldSamplerPatch } from '../../../src/gpu/index.js';
import type { AutoFrame, AutoHost, AutoProposal } from '../auto/autoPairs.js';
import { autoWorldPatches, discInQuad } from '../auto/autoPatches.js';
import { XrAnchoredPoint } from './xrAnchoredPoint.js';
import type { XrCameraFrame } from './xrCameraFrame.js';
import { XrCameraReadout } from './xrCameraReadout.js';
import type { AnchoredBy } from './xrTaps.js';

/** The frame a proposal was made on: its camera and ground, to cast the accepted regions with. */
interface ProposalView {
  worldFromCamera: number[];
  intrinsics: CameraIntrinsics;
  plane: { point: Vec3; normal: Vec3 };
}

export class XrAutoPairs {
  readonly host: AutoHost;
  private readonly readout: XrCameraReadout;
  private wanted: ((frame: AutoFrame | null) => void) | null = null;
  private view: ProposalView | null = null;
  private accepted: readonly AutoProposal[] | null = null;

  constructor(
    gl: WebGL2RenderingContext,
    /** Replaces the automatic patches and their anchored points (both [] to remove them). */
    private readonly setPatches: (patches: WorldSamplerPatch[], points: XrAnchoredPoint[]) => void,
  ) {
    this.readout = new XrCameraReadout(gl);
    this.host = {
      autoFrame: () => {
        this.wanted?.(null);
        return new Promise<AutoFrame | null>((resolve) => (this.wanted = resolve));
      },
      setAutoPairs: (pairs) => {
        this.accepted = pairs;
      },
    };
  }

  /** Inside each XR frame: serves a waiting proposal, and places accepted pairs. */
  frame(
    xrFrame: XRFrame,
    referenceSpace: XRReferenceSpace,
    camera: XrCameraFrame | null,
    groundFound: boolean,
    groundPoint: Readonly<Vec3>,
    groundNormal: Readonly<Vec3>,
    sun: Readonly<Vec3>,
    /** The detected planes, world frame: a new array only when they changed (XrPlanes.planes). */
    planes: readonly RecordingPlane[],
  ): void {
    if (this.wanted) {
      const resolve = this.wanted;
      const source = camera?.frame.texture ?? null;
      if (!camera || !source || !groundFound) {
        // No pixels (no camera access) or no ground yet: nothing to propose on.
        this.wanted = null;
        resolve(null);
      } else {
        const { width, height } = camera.frame;
        const image = this.readout.read(source, width, height);
        this.wanted = null;
        if (!image) resolve(null);
        else {
          const view: ProposalView = {
            worldFromCamera: Array.from(camera.camera.worldFromCamera),
            intrinsics: { ...camera.camera.intrinsics },
            plane: { point: [...groundPoint] as Vec3, normal: [...groundNormal] as Vec3 },
          };
          this.view = view;
          // The proposer's createImageBitmap takes the frame in this frame's microtasks, before the
          // readout's next read closes it (xrCameraReadout.ts).
          resolve({
            source: image,
            width,
            height,
            sunDirectionWorld: [sun[0], sun[1], sun[2]],
            groundView: { kind: 'camera', ...view },
            planesWorld: planes,
          });
        }
      }
    }
    const pairs = this.accepted;
    if (pairs === null) return;
    this.accepted = null;
    const view = this.view;
    if (!view || pairs.length === 0) return this.setPatches([], []);
    const quads = autoWorldPatches(pairs, view.worldFromCamera, view.intrinsics, view.plane);
    const patches: WorldSamplerPatch[] = [];
    const points: XrAnchoredPoint[] = [];
    for (const q of quads) {
      if (q.shape.type !== 'quad') continue;
      const disc = discInQuad(q.shape, view.plane.normal);
      patches.push({ ...q, shape: disc });
      let anchor: Promise<XRAnchor> | null = null;
      let by: AnchoredBy = 'none';
      try {
        if (xrFrame.createAnchor) {
          const [x, y, z] = disc.center;
          anchor = xrFrame.createAnchor(new XRRigidTransform({ x, y, z }), referenceSpace);
          by = 'pose';
        }
      } catch {
        // anchors not enabled in this session: the disc stays where it was cast
      }
      points.push(new XrAnchoredPoint(disc.center, anchor, by));
    }
    this.setPatches(patches, points);
  }

  dispose(): void {
    this.wanted?.(null);
    this.wanted = null;
    this.readout.dispose();
  }
}
