"""Scoring and the report of the accuracy benchmark (tables for docs/accuracy.md, one figure).

Errors, per estimate:
- ratio: (E⊥sun/E⊥sky)_est / (E⊥sun/E⊥sky)_true − 1 per channel; "ratio %" is the largest |·| of
  the three channels;
- chromaticity: the angle between the estimated and the true RGB vector, degrees (the angular
  error of colour constancy, Hordley & Finlayson 2006, JOSA A 23(5)), for the sun and the sky;
- absolute: Y_est/Y_true − 1 of the sun and of the sky irradiance (Y of Eq. 11).
The truth is the frame's ground truth in its own linear units (recording.py).
"""
from __future__ import annotations

import statistics
from datetime import date

import numpy as np

Y = np.array([0.2126, 0.7152, 0.0722])
GOAL_EXACT_RATIO_PCT = 0.5
GOAL_DEFAULT_RATIO_PCT = 2.0
GOAL_DEFAULT_CHROMA_DEG = 1.0


def angle_deg(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def score(sun, sky, true_sun, true_sky, ratio=None) -> dict | None:
    if sun is None or sky is None:
        return None
    sun, sky, ts, tk = (np.asarray(x, float) for x in (sun, sky, true_sun, true_sky))
    est_ratio = np.asarray(ratio, float) if ratio is not None else sun / sky
    ratio_err = est_ratio / (ts / tk) - 1.0
    return {
        "ratio_err": ratio_err.tolist(),
        "ratio_pct": float(100 * np.max(np.abs(ratio_err))),
        "sun_deg": angle_deg(sun, ts),
        "sky_deg": angle_deg(sky, tk),
        "sun_abs_pct": float(100 * (sun @ Y / (ts @ Y) - 1.0)),
        "sky_abs_pct": float(100 * (sky @ Y / (tk @ Y) - 1.0)),
    }


def _fmt(x, digits=2):
    return "—" if x is None else f"{x:.{digits}f}"


def _pct_signed(x, digits=2):
    return "—" if x is None else f"{x:+.{digits}f}"


def _table(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" if i else "---" for i in range(len(header))) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def _agg(values: list[float]) -> tuple[float | None, float | None]:
    v = [abs(x) for x in values if x is not None]
    return (statistics.median(v), max(v)) if v else (None, None)


#: The estimator variants scored over all model scenes (estimateCases.ts), in the report's order.
VARIANTS = (
    ("v-1", "V = 1 assumed (the paper's open plane), true V < 1"),
    ("v-planes", "V from planes (the scene's boxes as faces; closed-form form factor)"),
    ("v-planes-perturbed", "V from planes, perturbed (±5 cm, ±3°; 4 draws per scene)"),
    ("rho-default", "ρ̄ = 0.25 (Eq. 10) instead of the scene's own"),
)


def _is_variant(name: str, variant: str) -> bool:
    """A row of `variant`: the name itself, or one of its numbered draws (v-planes-perturbed-2)."""
    return name == variant or (name.startswith(variant + "-") and name[len(variant) + 1 :].isdigit())


def variant_table(scored: dict, model_cases: list[str], cameras=("textured", "default"), variants=VARIANTS) -> tuple[list[list[str]], dict]:
    """Rows of the "what the model leaves out" table for `variants`, and their summary."""
    rows, summary = [], {}
    for variant, desc in variants:
        for cam in cameras:
            ok = [v for (c, cm, var), v in scored.items() if c in model_cases and cm == cam and _is_variant(var, variant)]
            if not ok:
                continue
            r_med, r_max = _agg([v["ratio_pct"] for v in ok])
            su = _agg([v["sun_abs_pct"] for v in ok])
            sk = _agg([v["sky_abs_pct"] for v in ok])
            scenes = len({c for (c, cm, var) in scored if c in model_cases and cm == cam and _is_variant(var, variant)})
            summary[f"{variant}|{cam}"] = {"ratio_pct_median": r_med, "ratio_pct_max": r_max, "estimates": len(ok), "scenes": scenes}
            rows.append([f"all {scenes} scenes" if scenes == len(model_cases) else f"{scenes} scenes", desc, f"`{cam}`", f"{_fmt(r_med)} (max {_fmt(r_max)})", "", "", f"median \\|{_fmt(su[0], 1)}\\|, max \\|{_fmt(su[1], 1)}\\|", f"median \\|{_fmt(sk[0], 1)}\\|, max \\|{_fmt(sk[1], 1)}\\|"])
    return rows, summary


def _pairs_v(pairs: dict | None, digits: int = 4) -> str:
    """A variant's V per pair ({pair: [lit, shadow]}) as "lit, shadow" ("; " between pairs)."""
    if not pairs:
        return "—"
    return "; ".join(f"{v[0]:.{digits}f}, {v[1]:.{digits}f}" for v in pairs.values())


def _pairs_v_difference(pairs: dict | None, reference: dict | None) -> str:
    if not pairs or not reference:
        return "—"
    return "; ".join(f"{pairs[k][0] - reference[k][0]:+.4f}, {pairs[k][1] - reference[k][1]:+.4f}".replace("-", "−") for k in pairs if k in reference)


def sky_visibility_scene_table(rows: list[dict], scored: dict, case_of: dict, model_cases: list[str]) -> str:
    """Per scene (`default` camera): each patch's V ray-traced and from planes, and the ratio error
    with true V, V = 1, V from planes and each perturbed draw. The full run and --partial both write
    it, so a full `make bench-accuracy` keeps the per-scene rows (it used to drop them)."""
    patches: dict = {}
    for r in rows:
        if r["camera"] == "default" and case_of.get(r["recording"]) in model_cases:
            patches.setdefault(case_of[r["recording"]], {})[r["variant"]] = {k: list(v) for k, v in r["sky_visibility"].items()}
    lines = [
        "| scene | V lit, shadow: ray-traced | from planes | planes − ray-traced | ratio %: true V | V = 1 | planes | perturbed draws |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for case in model_cases:
        if case not in patches:
            continue
        v = patches[case]
        ratio = {var: s["ratio_pct"] for (c, cam, var), s in scored.items() if c == case and cam == "default"}
        draws = ", ".join(_fmt(ratio[k]) for k in sorted(ratio) if _is_variant(k, "v-planes-perturbed") and k != "v-planes-perturbed")
        lines.append(
            f"| {case} | {_pairs_v(v.get('true-v'))} | {_pairs_v(v.get('v-planes'))} | {_pairs_v_difference(v.get('v-planes'), v.get('true-v'))} | "
            f"{_fmt(ratio.get('true-v'))} | {_fmt(ratio.get('v-1'))} | {_fmt(ratio.get('v-planes'))} | {draws or '—'} |"
        )
    return "\n".join(lines)


def build(meta: list[dict], rows: list[dict], sequence: dict | None, sample_manifest: dict | None, cameras: dict, spp: tuple[int, int], machine: str, elapsed_s: float) -> dict:
    info = {m["case"]: m for m in meta}
    case_of = {m["dir"]: m["case"] for m in meta}
    scored: dict[tuple[str, str, str], dict] = {}
    status: dict[tuple[str, str, str], str] = {}
    for r in rows:
        key = (case_of[r["recording"]], r["camera"], r["variant"])
        status[key] = r["status"]
        s = score(r["sun"], r["sky"], r["true_sun"], r["true_sky"], r["ratio"])
        if s is not None:
            scored[key] = s
    model_cases = [m["case"] for m in meta if m["kind"] == "model"]
    effect_cases = [m["case"] for m in meta if m["kind"] != "model"]

    def get(case, camera, variant="true-v"):
        return scored.get((case, camera, variant))

    md: list[str] = []
    md.append("# Accuracy against physically based ground truth\n")
    md.append(
        "lumbra's estimator (`estimateDaylight`, with the recording's patch projection and robust patch means) on scenes "
        "rendered by Mitsuba 3 (`llvm_ad_rgb`) under a directional sun and a uniform sky of known colour and strength. "
        "Each scene is rendered once under the sun alone and once under the sky alone; every camera emulation is a "
        "post-process of the same two images, so the rows below differ only in what the camera does. The sun's direction "
        "is lumbra's own SPA for the scene's place (Cairo, 30.04° N) and UTC time on 2025-06-21. Generator: "
        "[bench/scenes](../bench/scenes/README.md); benchmark: `bench/accuracy`.\n"
    )
    md.append(
        f"Regenerate: `make bench-accuracy` (renders {len(meta)} scenes at {cases_size(meta)} pixels, {spp[0]} samples per pixel for the sun image, "
        f"{spp[1]} for the sky; {elapsed_s / 60:.1f} min on {machine}; measured {date.today().isoformat()}).\n"
    )
    md.append(
        "Errors: **ratio** is the largest over the three channels of |(E⊥sun/E⊥sky)_est / (E⊥sun/E⊥sky)_true − 1|; **sun °** and "
        "**sky °** are the angles between estimated and true RGB (chromaticity error); **abs** is the error of the luminance (Eq. 11) "
        "of the irradiance. Unless a row says otherwise the estimator gets the true sky visibilities (ray-traced, written into the "
        "recording's patches) and ρ̄ of Eq. 10 is the scene's own (π·Ȳ/k with the true k), so that abs shows the camera's effect, not "
        "how far the ground is from ρ̄ = 0.25 (that has its own row).\n"
    )

    # --- exact inputs ---------------------------------------------------------------------------------
    exact_rows, exact_vals, textured_vals = [], [], []
    for c in model_cases:
        s = get(c, "exact")
        tx = get(c, "textured")
        m = info[c]
        v = m["sky_visibility"]
        exact_vals.append(s["ratio_pct"] if s else None)
        textured_vals.append(tx["ratio_pct"] if tx else None)
        exact_rows.append([
            c, _fmt(m["zenith_deg"], 1), _fmt(v.get("lit"), 3), _fmt(v.get("shadow"), 3), _fmt(m["lit_normal_dot_sun"], 3),
            _fmt(s and s["ratio_pct"], 3) if s else status.get((c, "exact", "true-v"), "—"),
            " / ".join(_pct_signed(100 * e, 3) for e in s["ratio_err"]) if s else "—",
            _fmt(s and s["sun_deg"], 3), _fmt(s and s["sky_deg"], 3), _pct_signed(s and s["sun_abs_pct"]), _pct_signed(s and s["sky_abs_pct"]),
            _fmt(tx and tx["ratio_pct"], 3) if tx else status.get((c, "textured", "true-v"), "—"),
        ])
    worst_exact = max((x for x in exact_vals if x is not None), default=None)
    worst_textured = max((x for x in textured_vals if x is not None), default=None)
    worst_textured_case = model_cases[textured_vals.index(worst_textured)] if worst_textured is not None else "—"
    md.append("## Exact inputs\n")
    md.append(
        "True sky visibilities, linear float frames, no noise, exact white balance, direct light only, and the ground's texture "
        "divided out with Mitsuba's albedo image: both patches have exactly the same albedo, so the paper's model holds. "
        "Mitsuba renders, beside each image, the albedo (`aov` integrator, `albedo`) at the very pixel samples of that image; "
        "the image times the ground texture's mean albedo over that albedo, pixel by pixel, is the same view with every surface "
        "of that one albedo (exact with direct light only, where a surface's radiance depends on its own albedo alone; "
        "lumbra_scenes.render.Renders.with_uniform_albedo). "
        f"Goal: ratio ≤ {GOAL_EXACT_RATIO_PCT} %. Worst case: **{_fmt(worst_exact, 3)} %**"
        f" ({'meets' if worst_exact is not None and worst_exact <= GOAL_EXACT_RATIO_PCT else 'misses'} the goal); median "
        f"{_fmt(statistics.median([x for x in exact_vals if x is not None]), 3)} %, and "
        f"{sum(1 for x in exact_vals if x is not None and x <= GOAL_EXACT_RATIO_PCT)} of {len(exact_vals)} scenes within it. What remains "
        "is Monte Carlo noise, nearly the same in every channel: of the ray-traced V written into the recording (1024 cosine-weighted "
        "rays per pixel's ground point) and of the sky render. Checked once (2026-12-14, these seeds, the ratio recomputed from plain "
        "patch means, which with the written V give lumbra's −0.19 % and +0.11 %): with V traced with 8192 rays per point instead, the "
        "ratio of asphalt-z40 is off by −0.09 % (not −0.19 %) and that of paving-z40 by −0.08 % (not +0.11 %); "
        "what is left then is the sky render's own noise (in paving-z40 its V in the shadow patch is 0.07 % above the 8192-ray V). The last column is "
        "the same camera on the real textured ground (`textured`): both patches cover the same texture, but their pixels sample it "
        "with different perspective weights, so their pixel-averaged albedos differ by a few tenths of a percent, which moves the "
        f"ratio by up to {_fmt(worst_textured, 3)} % ({worst_textured_case}).\n"
    )
    md.append(_table(["case", "zenith °", "V lit", "V shadow", "n·s", "ratio %", "ratio error r / g / b %", "sun °", "sky °", "abs sun %", "abs sky %", "ratio %, textured"], exact_rows) + "\n")

    # --- camera effects -----------------------------------------------------------------------------
    cam_rows = []
    cam_summary = {}
    # exact and textured first, the single effects (on top of textured) after them in their order.
    for cam in sorted(cameras, key=lambda name: name not in ("exact", "textured")):
        desc = cameras[cam][1]
        vals = [get(c, cam) for c in model_cases]
        ok = [v for v in vals if v]
        r_med, r_max = _agg([v["ratio_pct"] for v in ok])
        su_med, su_max = _agg([v["sun_deg"] for v in ok])
        sk_med, sk_max = _agg([v["sky_deg"] for v in ok])
        as_med, _ = _agg([v["sun_abs_pct"] for v in ok])
        ak_med, _ = _agg([v["sky_abs_pct"] for v in ok])
        failures = sorted({status[(c, cam, "true-v")] for c in model_cases if not get(c, cam)})
        cam_summary[cam] = {"estimates": len(ok), "cases": len(model_cases), "ratio_pct_median": r_med, "ratio_pct_max": r_max, "sun_deg_median": su_med, "sun_deg_max": su_max, "sky_deg_median": sk_med, "sky_deg_max": sk_max, "sun_abs_pct_median": as_med, "sky_abs_pct_median": ak_med, "no_estimate_statuses": failures}
        cam_rows.append([f"`{cam}`", desc, f"{len(ok)}/{len(model_cases)}" + (f" ({', '.join(failures)})" if failures else ""), _fmt(r_med), _fmt(r_max), _fmt(su_med), _fmt(su_max), _fmt(sk_med), _fmt(sk_max), _fmt(as_med), _fmt(ak_med)])
    d = cam_summary["default"]
    default_ok = d["ratio_pct_max"] is not None and d["ratio_pct_max"] <= GOAL_DEFAULT_RATIO_PCT and max(d["sun_deg_max"], d["sky_deg_max"]) <= GOAL_DEFAULT_CHROMA_DEG
    md.append("## Camera effects\n")
    md.append(
        "`exact` as above; `textured`, the same camera on the real textured ground; then each effect alone on top of `textured`, "
        f"then all together (`default`), over the {len(model_cases)} scenes above. "
        f"Goal for `default`: ratio ≤ {GOAL_DEFAULT_RATIO_PCT} %, chromaticity ≤ {GOAL_DEFAULT_CHROMA_DEG}°. `default`: ratio median "
        f"{_fmt(d['ratio_pct_median'])} %, worst {_fmt(d['ratio_pct_max'])} %; sun {_fmt(d['sun_deg_max'])}°, sky {_fmt(d['sky_deg_max'])}° at worst "
        f"(**{'meets' if default_ok else 'misses'}** the goal). |abs| columns are medians of |error|.\n"
    )
    md.append(_table(["camera", "what it does", "estimates", "ratio % median", "ratio % max", "sun ° median", "sun ° max", "sky ° median", "sky ° max", "abs sun %", "abs sky %"], cam_rows) + "\n")
    md.append(
        "How to read it: the sun-to-sky ratio depends only on β = P′/P per channel (Eq. 8), so a per-channel gain — white balance, "
        "exposure — cannot move it; quantisation, noise and compression can, and they matter most in the dark shadow patch "
        "(asphalt in shade is about code 30 of 255, where one code is 5 % in linear light). Sensor noise averages out over a "
        "patch's few hundred pixels to about 1–2 %. JPEG is the largest effect: it smooths away the pixel-to-pixel variation that "
        "otherwise dithers the 8-bit rounding, so a flat dark shadow decodes up to half a code off in each channel, the same way "
        "in every block — a bias of a few percent that averaging cannot remove; grass, whose texture varies in colour, suffers "
        "least. `default` is the live feed lumbra reads (WebXR raw camera access and getUserMedia frames are uncompressed); "
        "`recorded` is footage that went through a JPEG encoder. A white-balance error leaves the ratio alone but breaks Eq. 9's "
        "\"same k in every channel\", so it turns the colour of both sun and sky by about its own angle (gains × (1.03, 1, 0.97) "
        "are 1.4° from neutral). Over-exposure by 1 EV clips only the brightest pixels, which the robust patch mean drops.\n"
    )

    # --- scene effects --------------------------------------------------------------------------------
    eff_rows = []
    # These break the model on purpose (one through the texture; ρ̄'s error depends on every
    # surface's albedo): on the real textured scene.
    for c in effect_cases:
        for cam in ("textured", "default"):
            s = get(c, cam)
            eff_rows.append([c, info[c]["note"], f"`{cam}`", _fmt(s and s["ratio_pct"]), _fmt(s and s["sun_deg"]), _fmt(s and s["sky_deg"]), _pct_signed(s and s["sun_abs_pct"]), _pct_signed(s and s["sky_abs_pct"])])
    variant_rows, variant_summary = variant_table(scored, model_cases)
    eff_rows += variant_rows
    md.append("## What the model leaves out\n")
    md.append(
        "Interreflections (the paper ignores light bounced off other surfaces, Sec. 3.1), patches of \"the same material\" that "
        "differ in their texture, sky visibility taken as 1 next to walls, and the paper's ρ̄ = 0.25. Rendered and scored as above; "
        "all on the real textured scene (`textured` and `default`), not with the texture divided out.\n"
    )
    md.append(_table(["scene", "what", "camera", "ratio %", "sun °", "sky °", "abs sun %", "abs sky %"], eff_rows) + "\n")
    md.append("Per scene (`default` camera): the lit and shadow patch's V, ray-traced (Mitsuba, the reference) and from planes, and the ratio error with each V:\n")
    md.append(sky_visibility_scene_table(rows, scored, case_of, model_cases) + "\n")

    # --- per case, default camera ------------------------------------------------------------------
    per_rows = []
    for c in model_cases + effect_cases:
        s = get(c, "default")
        per_rows.append([c, info[c]["note"], _fmt(s and s["ratio_pct"]) if s else status.get((c, "default", "true-v"), "—"), _fmt(s and s["sun_deg"]), _fmt(s and s["sky_deg"]), _pct_signed(s and s["sun_abs_pct"]), _pct_signed(s and s["sky_abs_pct"])])
    md.append("## Every scene through the default camera\n")
    md.append(_table(["scene", "what", "ratio %", "sun °", "sky °", "abs sun %", "abs sky %"], per_rows) + "\n")

    # --- sequence ------------------------------------------------------------------------------------
    seq_summary = None
    plot_seq = None
    if sequence and sample_manifest:
        seq_summary, plot_seq, seq_md = _sequence(sequence, sample_manifest)
        md.append(seq_md)

    headline = (
        f"exact inputs: worst ratio error {_fmt(worst_exact, 3)} % (goal ≤ {GOAL_EXACT_RATIO_PCT} %; {_fmt(worst_textured, 3)} % with the real texture); "
        f"default camera: ratio median {_fmt(d['ratio_pct_median'])} % / "
        f"worst {_fmt(d['ratio_pct_max'])} %, chromaticity worst sun {_fmt(d['sun_deg_max'])}° sky {_fmt(d['sky_deg_max'])}° (goal ≤ {GOAL_DEFAULT_RATIO_PCT} %, ≤ {GOAL_DEFAULT_CHROMA_DEG}°)"
    )
    md.insert(3, f"**Summary**: {headline}.\n\n![left: ratio error against sun zenith per camera effect; right: the sample recording's sun-to-sky ratio over time, truth and lumbra](images/accuracy.png)\n")
    summary = {"exact_ratio_pct_max": worst_exact, "textured_ratio_pct_max": worst_textured, "cameras": cam_summary, "sky_visibility_variants": variant_summary, "sequence": seq_summary, "cases": {f"{c}|{cam}|{var}": v for (c, cam, var), v in scored.items()}}
    zen = {c: info[c]["zenith_deg"] for c in model_cases}
    return {"markdown": "\n".join(md), "summary": summary, "headline": headline, "scored": scored, "zenith": zen, "sequence_plot": plot_seq}


def cases_size(meta) -> str:
    from cases import INTRINSICS

    return f"{INTRINSICS.width}×{INTRINSICS.height}"


def _rgb(row: dict, prefix: str):
    try:
        return np.array([float(row[f"{prefix}_{c}"]) for c in "rgb"])
    except (ValueError, KeyError):
        return None


def _sequence(sequence: dict, manifest: dict):
    frames = manifest["frames"]
    cover = np.array([f["ground_truth"].get("cloud_cover", 0.0) for f in frames])
    clipped = np.array([f["ground_truth"].get("clipped_fraction", 0.0) for f in frames])
    t = np.arange(len(frames)) / 30.0
    out_rows, summary, plot = [], {}, {"t": t.tolist(), "cover": cover.tolist()}
    for mode in ("raw", "filtered"):
        rows = sequence[mode]
        sunny_ratio, sunny_sun_deg, sunny_sky_deg, sky_abs, sun_abs, covered_sky_abs, covered_sun_frac, covered_true_frac = [], [], [], [], [], [], [], []
        est_sun_g, est_sky_g, true_sun_g, true_sky_g = [], [], [], []
        statuses: dict[str, int] = {}
        for i, r in enumerate(rows):
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
            sun, sky, ts, tk = _rgb(r, "sun"), _rgb(r, "sky"), _rgb(r, "true_sun"), _rgb(r, "true_sky")
            true_sun_g.append(ts[1])
            true_sky_g.append(tk[1])
            est_sun_g.append(float(sun[1]) if sun is not None else float("nan"))
            est_sky_g.append(float(sky[1]) if sky is not None else float("nan"))
            if sun is None:
                continue
            sky_abs.append(100 * (sky @ Y / (tk @ Y) - 1))
            if cover[i] == 0.0:
                s = score(sun, sky, ts, tk)
                sunny_ratio.append(s["ratio_pct"])
                sunny_sun_deg.append(s["sun_deg"])
                sunny_sky_deg.append(s["sky_deg"])
                sun_abs.append(s["sun_abs_pct"])
            elif cover[i] == 1.0:
                covered_sky_abs.append(100 * (sky @ Y / (tk @ Y) - 1))
                covered_sun_frac.append(float(sun @ Y / (tk @ Y)))
                covered_true_frac.append(float(ts @ Y / (tk @ Y)))
        p = lambda v, q: float(np.percentile(np.abs(v), q)) if v else None  # noqa: E731
        summary[mode] = {
            "frames": len(rows),
            "statuses": statuses,
            "sunny_frames_scored": len(sunny_ratio),
            "sunny_ratio_pct_median": p(sunny_ratio, 50),
            "sunny_ratio_pct_p95": p(sunny_ratio, 95),
            "sunny_sun_deg_median": p(sunny_sun_deg, 50),
            "sunny_sky_deg_median": p(sunny_sky_deg, 50),
            "sunny_sun_abs_pct_median": p(sun_abs, 50),
            "sky_abs_pct_median": p(sky_abs, 50),
            "covered_sky_abs_pct_median": p(covered_sky_abs, 50),
            "covered_sun_over_sky_median": float(np.median(covered_sun_frac)) if covered_sun_frac else None,
            "covered_true_sun_over_sky_median": float(np.median(covered_true_frac)) if covered_true_frac else None,
        }
        plot[mode] = {"sun_g": est_sun_g, "sky_g": est_sky_g}
        out_rows.append([
            mode, ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())), _fmt(summary[mode]["sunny_ratio_pct_median"]), _fmt(summary[mode]["sunny_ratio_pct_p95"]),
            _fmt(summary[mode]["sunny_sun_deg_median"]), _fmt(summary[mode]["sunny_sky_deg_median"]), _fmt(summary[mode]["sunny_sun_abs_pct_median"], 1),
            _fmt(summary[mode]["sky_abs_pct_median"], 1), f'{_fmt(summary[mode]["covered_sun_over_sky_median"], 3)} (true {_fmt(summary[mode]["covered_true_sun_over_sky_median"], 3)})',
        ])
    plot["true_sun_g"], plot["true_sky_g"] = true_sun_g, true_sky_g
    n_clip = int(np.sum(clipped > 0))
    md = "## The sample recording, frame by frame\n\n"
    md += (
        f"`examples/sample-recording`: {len(frames)} frames ({len(frames) / 30:.1f} s at 30 fps), handheld, recorded footage (the `recorded` camera with "
        f"JPEG 85), auto-exposure lagging by τ = 0.35 s; a cloud covers the sun from 3.0 s to 6.6 s (edges 0.6 s). Run through the "
        "command line, `lumbra estimate --recording examples/sample-recording [--raw]`, which takes V from the recording's patches "
        f"and ρ̄ = 0.25 (so abs includes Eq. 10's albedo assumption). {n_clip} frames have clipped pixels somewhere (the exposure "
        "catching up after the sun returns). Ratio and colour are scored on the sunny frames; \"sun/sky under cloud\" is the "
        "estimated E⊥sun over the true E⊥sky (luminance) in the fully covered frames, where 3 % of the sun gets through: a small "
        "sun term measured as the small difference between two nearly equal patches, which JPEG's bias of a few percent in β "
        "swamps. The abs columns are dominated by ρ̄ = 0.25 against this courtyard's own mean albedo and shade.\n\n"
    )
    md += _table(["estimates", "status counts", "ratio % median", "ratio % p95", "sun ° median", "sky ° median", "abs sun % median", "abs sky % median", "sun/sky under cloud"], out_rows) + "\n"
    return summary, plot, md


def plot(results: dict, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scored, zen = results["scored"], results["zenith"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    ax = axes[0]
    asphalt = sorted((c for c in zen if c.startswith("asphalt-z")), key=lambda c: zen[c])
    for cam, style in (("exact", "o-"), ("textured", "o:"), ("srgb8", "s--"), ("noise", "v:"), ("default", "D-"), ("recorded", "^--")):
        xs, ys = [], []
        for c in asphalt:
            s = scored.get((c, cam, "true-v"))
            if s:
                xs.append(zen[c])
                ys.append(max(s["ratio_pct"], 1e-3))
        ax.plot(xs, ys, style, label=cam, ms=4)
    ax.axhline(GOAL_EXACT_RATIO_PCT, color="grey", lw=0.8, ls=":")
    ax.axhline(GOAL_DEFAULT_RATIO_PCT, color="grey", lw=0.8, ls="--")
    ax.set_yscale("log")
    ax.set_xlabel("sun zenith (°)")
    ax.set_ylabel("E⊥sun/E⊥sky error, worst channel (%)")
    ax.set_title("asphalt under a canopy: camera effects")
    ax.legend(fontsize=8)
    ax = axes[1]
    seq = results.get("sequence_plot")
    if seq:
        t = np.asarray(seq["t"])
        cover = np.asarray(seq["cover"])
        ax.fill_between(t, 0, 1, where=cover > 0, color="0.9", transform=ax.get_xaxis_transform(), label="cloud over the sun")
        # The sun-to-sky ratio (green): scale-free, so the paper's ρ̄ = 0.25 (which scales both
        # irradiances alike) does not hide how well the estimate follows the cloud.
        true_ratio = np.asarray(seq["true_sun_g"]) / np.asarray(seq["true_sky_g"])
        ax.plot(t, true_ratio, color="black", lw=1.5, label="true E⊥sun/E⊥sky (g)")
        ax.plot(t, np.asarray(seq["raw"]["sun_g"]) / np.asarray(seq["raw"]["sky_g"]), ".", color="darkorange", ms=3, alpha=0.7, label="lumbra, per frame (--raw)")
        ax.plot(t, np.asarray(seq["filtered"]["sun_g"]) / np.asarray(seq["filtered"]["sky_g"]), "-", color="tab:blue", lw=1, label="lumbra, filtered")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("E⊥sun / E⊥sky, green")
        ax.set_title("sample recording: a cloud passes over the sun")
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
