/**
 * What lies on each side of a true sun shadow along the sun's azimuth, on the rendered scenes
 * (the Mitsuba stills, the sample's frames with a generator mask): evidence for or against a
 * proposal rule that uses the sun direction (issue 10: "shadows fall away from the sun"). Run:
 * `npx tsx bench/auto/sunSide.ts`.
 *
 * From the generator's masks (shadow_masks.py: 255 shadowed ground, 0 lit ground, 128 not
 * ground) and each frame's camera, ground plane and sun: every shadowed ground pixel's ground
 * point X is stepped by STEP_M along the sun's horizontal direction (towards the sun) and against
 * it, and the pixel that sees the stepped point is read. Where that pixel is no longer shadow, the
 * step crossed the shadow's sun-ward (or anti-sun) boundary: the counts say what is beyond it —
 * lit ground, something that is not ground (the caster, a wall), or the image's edge.
 */
import { existsSync, readFileSync } from 'node:fs';
import pngjs from 'pngjs';
import { readRecording } from '../../src/node/recordingFiles.js';
import { frameSunDirectionWorld } from '../../src/recording/frameSun.js';
import type { RecordingFrame, RecordingManifest } from '../../src/recording/manifest.js';

const STEP_M = 0.05;

type Beyond = 'lit' | 'not-ground' | 'outside';

function sideCounts(manifest: RecordingManifest, frame: RecordingFrame, mask: Uint8Array) {
  const m = frame.camera.world_from_camera;
  const k = frame.camera.intrinsics;
  const { width, height } = k;
  const sun = frameSunDirectionWorld(manifest, frame, [0, 0, 0]);
  const n = manifest.ground_plane.normal;
  const p0 = manifest.ground_plane.point;
  // The sun's direction within the ground plane, unit.
  const sn = sun[0] * n[0] + sun[1] * n[1] + sun[2] * n[2];
  const h = [sun[0] - sn * n[0], sun[1] - sn * n[1], sun[2] - sn * n[2]];
  const hl = Math.hypot(...h);
  const eye = [m[12]!, m[13]!, m[14]!];
  const toPixel = (x: number[]): [number, number] | null => {
    const d = [x[0]! - eye[0]!, x[1]! - eye[1]!, x[2]! - eye[2]!];
    // Camera coordinates: Rᵀ·d (the columns of the upper 3×3 are the camera's axes in the world).
    const cx = m[0]! * d[0]! + m[1]! * d[1]! + m[2]! * d[2]!;
    const cy = m[4]! * d[0]! + m[5]! * d[1]! + m[6]! * d[2]!;
    const cz = m[8]! * d[0]! + m[9]! * d[1]! + m[10]! * d[2]!;
    if (cz >= 0) return null;
    return [k.cx + (k.fx * cx) / -cz, k.cy - (k.fy * cy) / -cz];
  };
  const counts = {
    toSun: { lit: 0, 'not-ground': 0, outside: 0 } as Record<Beyond, number>,
    awayFromSun: { lit: 0, 'not-ground': 0, outside: 0 } as Record<Beyond, number>,
  };
  for (let v = 0; v < height; v++)
    for (let u = 0; u < width; u++) {
      if (mask[v * width + u] !== 255) continue;
      const c = [(u + 0.5 - k.cx) / k.fx, -(v + 0.5 - k.cy) / k.fy, -1];
      const d = [0, 1, 2].map((r) => m[r]! * c[0]! + m[4 + r]! * c[1]! + m[8 + r]! * c[2]!);
      const facing = d[0]! * n[0] + d[1]! * n[1] + d[2]! * n[2];
      const t = ((p0[0] - eye[0]!) * n[0] + (p0[1] - eye[1]!) * n[1] + (p0[2] - eye[2]!) * n[2]) / facing;
      if (!(t > 0)) continue;
      const x = [0, 1, 2].map((i) => eye[i]! + t * d[i]!);
      for (const [side, sign] of [
        ['toSun', 1],
        ['awayFromSun', -1],
      ] as const) {
        const q = toPixel(x.map((xi, i) => xi + (sign * STEP_M * h[i]!) / hl));
        const qu = q ? Math.floor(q[0]) : -1;
        const qv = q ? Math.floor(q[1]) : -1;
        if (!q || qu < 0 || qv < 0 || qu >= width || qv >= height) {
          counts[side].outside++;
          continue;
        }
        const beyond = mask[qv * width + qu]!;
        if (beyond === 0) counts[side].lit++;
        else if (beyond === 128) counts[side]['not-ground']++;
      }
    }
  return counts;
}

const cases: { dir: string; name: string; frame: number; maskFile: string }[] = [];
for (const name of ['canopy-asphalt-z40', 'slope-grass-z25', 'wall-paving-z55'])
  cases.push({ dir: `test/fixtures/scenes/${name}`, name, frame: 0, maskFile: `${name}.png` });
for (let f = 0; f <= 300; f += 30)
  cases.push({
    dir: 'examples/sample-recording',
    name: 'sample',
    frame: f,
    maskFile: `sample-${String(f).padStart(4, '0')}.png`,
  });

const share = (c: Record<Beyond, number>): string => {
  const total = c.lit + c['not-ground'] + c.outside;
  return total === 0
    ? 'no boundary'
    : `lit ${((100 * c.lit) / total).toFixed(0)} %, not ground ${((100 * c['not-ground']) / total).toFixed(0)} %, image edge ${((100 * c.outside) / total).toFixed(0)} % (${total} px)`;
};
for (const c of cases) {
  const file = new URL(`masks/${c.maskFile}`, import.meta.url).pathname;
  if (!existsSync(file)) continue;
  const { manifest } = readRecording(c.dir);
  const frame = manifest.frames[c.frame]!;
  const png = pngjs.PNG.sync.read(readFileSync(file));
  const mask = Uint8Array.from({ length: png.width * png.height }, (_, p) => png.data[p * 4]!);
  const counts = sideCounts(manifest, frame, mask);
  console.log(
    `${c.name} ${c.frame}: towards the sun: ${share(counts.toSun)}; away from it: ${share(counts.awayFromSun)}`,
  );
}
