/**
 * EMULATION (test only): WebXR lighting estimation, which iwer does not have. The light probe's
 * space is iwer's global space (the session's `local-floor`), and every frame's estimate is fixed:
 * a primary light along the recording's ground-truth sun direction with its E⊥sun as intensity,
 * and ambient spherical harmonics holding only L00 = (E⊥sky / π) / Y00, the uniform radiance that
 * gives E⊥sky on level ground. ARCore's numbers would be in its own units; these are chosen so a
 * test can check, exactly, that the app reads and turns the browser's estimate right.
 */
import { P_DEVICE, XRFrame, XRSession, type XRDevice } from 'iwer';

export interface EmulatedLight {
  sunDirectionWorld: [number, number, number];
  sunIrradiance: [number, number, number];
  skyIrradiance: [number, number, number];
}

const Y00 = 1 / (2 * Math.sqrt(Math.PI));

export function installLightEstimation(device: XRDevice, light: EmulatedLight): void {
  const probe = Object.assign(new EventTarget(), { probeSpace: device[P_DEVICE].globalSpace });
  const coefficients = new Float32Array(27);
  for (let c = 0; c < 3; c++) coefficients[c] = light.skyIrradiance[c]! / Math.PI / Y00;
  const [x, y, z] = light.sunDirectionWorld;
  const estimate = {
    sphericalHarmonicsCoefficients: coefficients,
    primaryLightDirection: new DOMPointReadOnly(x, y, z, 0),
    primaryLightIntensity: new DOMPointReadOnly(...light.sunIrradiance, 1),
  };
  Object.assign(XRSession.prototype, { requestLightProbe: () => Promise.resolve(probe) });
  Object.assign(XRFrame.prototype, { getLightEstimate: (p: unknown) => (p === probe ? estimate : null) });
}
