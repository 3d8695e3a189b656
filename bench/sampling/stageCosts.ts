/**
 * Where one XR-texture submit's main-thread CPU goes (bench/sampling-stages.ts), stage by stage:
 * each animation-frame callback of a stage runs that stage `repeats` times and nothing else, so
 * the trace's thread time of the callback (`tdur`), less an empty callback's, over `repeats` is
 * the stage's CPU time — amplified above the trace's and the load's noise. The stages are the
 * sampler's own methods (reached past `private`: a diagnostic, not an API), on the bench's scene
 * (1280×720, two discs), after a warm-up of unpaced submits.
 */
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import { DaylightPipeline } from '../../src/gpu/daylightPipeline.js';
import { PatchSampler } from '../../src/gpu/patchSampler.js';
import { createSamplerFrame, FrameUploader } from '../../src/gpu/samplerFrame.js';
import type { SamplingBenchArgs } from './samplingPage.js';

/* eslint-disable @typescript-eslint/no-explicit-any -- the sampler's private stages, on purpose */

function frameOnce(): Promise<void> {
  return new Promise((r) => requestAnimationFrame(() => r()));
}

export async function stageCosts(
  args: SamplingBenchArgs,
  repeats: number,
  callbacks: number,
  stageNames: readonly string[],
): Promise<string[]> {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 4;
  const gl = canvas.getContext('webgl2', { antialias: false, depth: false, stencil: false })!;
  const { width, height } = args;
  const pixels = new Uint8Array(width * height * 4).fill(128);
  const uploader = new FrameUploader(gl);
  const frame = createSamplerFrame();
  uploader.uploadPixels(pixels, width, height, frame);
  frame.camera = { worldFromCamera: args.camera.world_from_camera, intrinsics: args.camera.intrinsics };
  const patches = args.patches.map((p) => ({ id: p.id, label: p.label, pair: p.pair, shape: p.shape }));
  const sampler = new PatchSampler(gl);
  sampler.setPatches(patches);
  const pipeline = new DaylightPipeline({ gl, patches, sunDirectionWorld: [0, 1, 0] });
  const s = sampler as any;
  const gpu = s.gpu;
  for (let i = 0; i < 40; i++) {
    await frameOnce();
    sampler.submit(frame);
    sampler.poll();
  }
  for (let i = 0; i < 200 && sampler.framesInFlight > 0; i++) {
    await frameOnce();
    sampler.poll();
  }
  const input = s.passInput;
  const result = s.records[0].result;
  const fbo = gl.createFramebuffer()!;
  const stages: Record<string, () => void> = {
    empty: () => {},
    // One trivial GL call (the cost of a call through Blink and the command buffer).
    'gl:activeTexture': () => gl.activeTexture(gl.TEXTURE0),
    'gl:bindFramebuffer': () => gl.bindFramebuffer(gl.FRAMEBUFFER, fbo),
    'gl:useProgram': () => gl.useProgram(gpu.pack.program),
    'gl:disable': () => gl.disable(gl.BLEND),
    'gl:flush': () => gl.flush(),
    'gl:fence+flush': () => {
      gl.deleteSync(gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0)!);
      gl.flush();
    },
    'js:project': () => {
      for (const p of sampler.patches) if (p.isWorld) p.footprint.project(frame.camera!, 16, 0.01);
    },
    'js:writeParams': () => s.writeParams(gpu.paramData, frame, result),
    'gl:bindState': () => gpu.bindState(frame.texture, null),
    'gl:uploadParams': () => gpu.uploadParams(input.paramTexels),
    'gl:runFrame': () => gpu.runFrame(input, 0),
    'gl:issueReadback': () => gpu.issueReadback(0, sampler.patches.length, 0, 1),
    'gl:isReady': () => gpu.readback.isReady(1),
    // A frame's parts as one submit does them (run with --repeats 1: a frame at a time).
    'frame:js': () => {
      for (const p of sampler.patches) if (p.isWorld) p.footprint.project(frame.camera!, 16, 0.01);
      s.writeParams(gpu.paramData, frame, result);
    },
    'frame:gl': () => {
      gpu.beginFrame(input);
      gpu.runFrame(input, 0);
    },
    'frame:gl+flush': () => {
      gpu.beginFrame(input);
      gpu.runFrame(input, 0);
      gl.flush();
    },
    // The bench's paced callback (run with --repeats 1; means, as most callbacks only poll).
    'pipeline:paced': () => {
      const wanted = pipeline.wantsFrame;
      pipeline.processFrame(wanted ? frame : null);
    },
    // One result through the pipeline: estimate, filter, events (no GL).
    'pipeline:onResult': () => (pipeline as any).onResult(result),
    'pipeline:pairsRead': () => (pipeline as any).pairs.read(result),
    'pipeline:estimate': () => {
      const pl = pipeline as any;
      pl.pairs.read(result);
      estimateDaylight(pl.estimateInput, pl.estimateTarget);
    },
    'pipeline:filter': () => (pipeline as any).filter.update((pipeline as any).noSample, Number.NaN),
    'pipeline:filterEstimate': () => {
      const pl = pipeline as any;
      if (pl.lastEstimate) pl.filter.update(pl.lastEstimate, 1);
    },
    submit: () => {
      sampler.submit(frame);
    },
    'submit+poll': () => {
      sampler.submit(frame);
      sampler.poll();
    },
  };
  const ran: string[] = [];
  try {
    for (const name of stageNames) {
      const stage = stages[name];
      if (!stage) continue;
      for (let c = 0; c < callbacks; c++) {
        await frameOnce();
        for (let i = 0; i < repeats; i++) stage();
        console.timeStamp(`stage:${name}`);
      }
      // Let the GPU drain what the stage queued before the next one.
      for (let i = 0; i < 200 && sampler.framesInFlight > 0; i++) {
        await frameOnce();
        sampler.poll();
      }
      gl.finish();
      ran.push(name);
    }
  } finally {
    gl.deleteFramebuffer(fbo);
    pipeline.dispose();
    sampler.dispose();
    uploader.dispose();
  }
  return ran;
}
