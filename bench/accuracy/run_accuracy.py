"""The accuracy benchmark (`make bench-accuracy`): lumbra's estimator against Mitsuba 3 ground truth.

1. Renders every scene of cases.CASES once (sun-only, sky-only; Mitsuba 3, llvm_ad_rgb) and writes
   it as a still recording under bench/accuracy/out/cases/<case>/, one frame per camera emulation of
   cases.CAMERAS, with exact linear sidecars; the `exact` frame is made from the view with the
   texture divided out by Mitsuba's albedo images (cases.TEXTURE_REMOVED).
2. Runs lumbra's estimator on them (bench/accuracy/estimateCases.ts: src/recording's patch sampling,
   src/estimate's estimator) and, for the time series, lumbra's command line on the bundled
   sample recording (`lumbra estimate --recording examples/sample-recording`, raw and filtered).
3. Scores: per channel the error of E⊥sun/E⊥sky, the chromaticity angle of sun and of sky (the
   angle between estimated and true RGB vectors, the colour-constancy "angular error", Hordley &
   Finlayson 2006), and the absolute irradiance error (luminance, Eq. 11).
4. Writes docs/accuracy.md, docs/images/accuracy.png and bench/accuracy/results.json.

Run from the repository root:  PYTHONPATH=bench/scenes .venv/bin/python bench/accuracy/run_accuracy.py
Only some scenes' sky-visibility rows (V = 1, V from planes, perturbed planes, true V), leaving the
docs alone:  … run_accuracy.py --partial --only wall-paving-z40 asphalt-z40 …
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import CAMERAS, CASES, INTRINSICS, TEXTURE_REMOVED  # noqa: E402

from lumbra_scenes import stills  # noqa: E402
from lumbra_scenes.fixtures import BENCH_DAY, BENCH_SITE  # noqa: E402
from lumbra_scenes.sun import REPO_ROOT, sun_positions, time_of_apparent_zenith  # noqa: E402

import report  # noqa: E402

OUT = REPO_ROOT / "bench" / "accuracy" / "out"
SAMPLE = REPO_ROOT / "examples" / "sample-recording"


def generate_cases(spp_sun: int, spp_sky: int, only: list[str] | None = None) -> list[dict]:
    meta = []
    cameras = {name: em for name, (em, _) in CAMERAS.items()}
    for i, case in enumerate(CASES):
        if only and case.name not in only:
            continue
        t0 = time.time()
        t = time_of_apparent_zenith(BENCH_SITE, BENCH_DAY, case.zenith_deg)
        pos = sun_positions(BENCH_SITE, [t])[0]
        layout = case.make(np.asarray(pos["direction_world"]), INTRINSICS)
        layout.spec.name = case.name
        still = stills.render_still(layout, spp_sun=spp_sun, spp_sky=spp_sky, max_depth=case.max_depth, seed=100 + i)
        out = OUT / "cases" / case.name
        stills.write_still_recording(out, still, BENCH_SITE, t, pos, cameras, f"accuracy case {case.name}: {case.note}", {"name": "lumbra-scenes", "case": case.name}, write_linear=True, seed=100 + i, untextured_cameras=TEXTURE_REMOVED, with_planes=True)
        meta.append({
            "case": case.name,
            "kind": case.kind,
            "note": case.note,
            "dir": str(out),
            "zenith_deg": pos["apparent_zenith_deg"],
            "sky_visibility": still.sky_visibility_pixels,
            "lit_normal_dot_sun": float(np.dot(np.asarray(layout.spec.patches[0].normal) / np.linalg.norm(layout.spec.patches[0].normal), pos["direction_world"])),
        })
        print(f"[{i + 1}/{len(CASES)}] {case.name}: {time.time() - t0:.1f} s", file=sys.stderr, flush=True)
    return meta


def run_estimator(dirs: list[str]) -> list[dict]:
    done = subprocess.run(["node", "--import", "tsx", "bench/accuracy/estimateCases.ts", *dirs], cwd=REPO_ROOT, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"estimateCases.ts failed:\n{done.stderr}")
    return json.loads(done.stdout)


def run_sequence(raw: bool) -> list[dict]:
    args = ["node", "--import", "tsx", "src/cli/main.ts", "estimate", "--recording", str(SAMPLE.relative_to(REPO_ROOT))] + (["--raw"] if raw else [])
    done = subprocess.run(args, cwd=REPO_ROOT, capture_output=True, text=True, check=False)
    if done.returncode not in (0, 3):
        raise RuntimeError(f"lumbra estimate failed ({done.returncode}):\n{done.stderr}")
    return list(csv.DictReader(io.StringIO(done.stdout)))


def partial_report(meta: list[dict], rows: list[dict], spp: tuple[int, int], elapsed_s: float) -> dict:
    """The sky-visibility rows (report.VARIANTS, and true V for the noise floor) for the cases
    rendered, and per patch the V each variant used beside the ray-traced one."""
    case_of = {m["dir"]: m["case"] for m in meta}
    scored = {}
    for r in rows:
        s = report.score(r["sun"], r["sky"], r["true_sun"], r["true_sky"], r["ratio"])
        if s is not None:
            scored[(case_of[r["recording"]], r["camera"], r["variant"])] = s
    model_cases = [m["case"] for m in meta if m["kind"] == "model"]
    table, summary = report.variant_table(scored, model_cases)
    floor, floor_summary = report.variant_table(scored, model_cases, variants=(("true-v", "true V (ray-traced), the noise floor"),))
    patches = {}
    for r in rows:
        if r["camera"] == "default":
            patches.setdefault(case_of[r["recording"]], {})[r["variant"]] = {pair: [round(v_lit, 4), round(v_shadow, 4)] for pair, (v_lit, v_shadow) in r["sky_visibility"].items()}
    lines = ["| scenes | what | camera | ratio % median (max) |", "|---|---|---|---:|"]
    lines += [f"| {t[0]} | {t[1]} | {t[2]} | {t[3]} |" for t in table]
    lines += [f"| {t[0]} | {t[1]} | {t[2]} | {t[3]} |" for t in floor]
    per_case = {c: {var: round(v["ratio_pct"], 2) for (case, cam, var), v in scored.items() if case == c and cam == "default"} for c in model_cases}
    lines += ["", report.sky_visibility_scene_table(rows, scored, case_of, model_cases)]
    return {
        "cases": model_cases,
        "spp": list(spp),
        "elapsed_s": round(elapsed_s, 1),
        "variants": summary,
        "true_v": floor_summary,
        "patch_sky_visibility": patches,
        "ratio_pct_default_camera": per_case,
        "markdown": "\n".join(lines),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    # ldsampler wants squares of powers of two (render.SAMPLER).
    parser.add_argument("--spp-sun", type=int, default=64)
    parser.add_argument("--spp-sky", type=int, default=256)
    parser.add_argument("--skip-render", action="store_true", help="reuse bench/accuracy/out/cases")
    parser.add_argument("--only", nargs="*", help="these cases only (a quick look; the report then covers only them)")
    parser.add_argument("--partial", action="store_true", help="render --only's cases (or all), score the sky-visibility rows (V = 1, V from planes, perturbed planes, true V) and V per patch, print them and write bench/accuracy/out/partial-results.json; docs/accuracy.md, results.json and the figure are left as they are")
    args = parser.parse_args()
    started = time.time()
    if args.partial:
        meta = generate_cases(args.spp_sun, args.spp_sky, args.only)
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / "partial-cases.json").write_text(json.dumps(meta, indent=2))
        partial = partial_report(meta, run_estimator([m["dir"] for m in meta]), (args.spp_sun, args.spp_sky), time.time() - started)
        (OUT / "partial-results.json").write_text(json.dumps(partial, indent=2) + "\n")
        print(partial["markdown"])
        return 0
    if args.skip_render:
        meta = json.loads((OUT / "cases.json").read_text())
        # The report states the time of the whole run, renders included.
        started -= float((OUT / "render_seconds.txt").read_text())
    else:
        meta = generate_cases(args.spp_sun, args.spp_sky, args.only)
        (OUT / "cases.json").write_text(json.dumps(meta, indent=2))
        (OUT / "render_seconds.txt").write_text(f"{time.time() - started:.1f}\n")
    rows = run_estimator([m["dir"] for m in meta])
    sequence = {"raw": run_sequence(True), "filtered": run_sequence(False)} if (SAMPLE / "recording.json").exists() else None
    sample_manifest = json.loads((SAMPLE / "recording.json").read_text()) if sequence else None
    machine = f"{platform.machine()}, {platform.system()}, Python {platform.python_version()}, Mitsuba 3.9.1 llvm_ad_rgb"
    results = report.build(meta, rows, sequence, sample_manifest, CAMERAS, spp=(args.spp_sun, args.spp_sky), machine=machine, elapsed_s=time.time() - started)
    (REPO_ROOT / "bench" / "accuracy" / "results.json").write_text(json.dumps(results["summary"], indent=2) + "\n")
    (REPO_ROOT / "docs" / "accuracy.md").write_text(results["markdown"])
    report.plot(results, REPO_ROOT / "docs" / "images" / "accuracy.png")
    print(results["headline"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
