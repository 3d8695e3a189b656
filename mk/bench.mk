# Benchmarks that need nothing beyond npm: `make bench-core` (SPA, estimator, filter; the same as
# `npm run bench`) and `make bench-real-shadows` (reads ../shared/datasets/real-shadows).
# `make bench-auto`: automatic lit/shadow pairs (src/pairs) on the real pairs, the Mitsuba stills
# and the bundled sample (bench/auto; writes bench/results/auto.json and docs/images/auto-pairs.jpg).
# `make bench` reruns every benchmark, one after the other (they time things: never in parallel):
# each writes its bench/results/*.json and, where it has one, its docs/*.md page and figure.
.PHONY: bench bench-real-shadows bench-core bench-auto

bench:
	$(MAKE) bench-core
	$(MAKE) bench-real-shadows
	$(MAKE) bench-auto
	$(MAKE) bench-render
	$(MAKE) bench-sampling
	$(MAKE) bench-accuracy
	$(MAKE) bench-augment

bench-core: install
	npm run bench

bench-real-shadows: install
	node --import tsx bench/real-shadows/run.ts

bench-auto: install
	node --import tsx bench/auto/run.ts

# `make bench-augment` (issue 11): lumbra's rendered augmentation against path-traced truth.
# Renders the ground truth with Mitsuba (bench/augment/render_truth.py: 8 scenes of the accuracy
# sweep, each without and with two virtual spheres, path depth 8; cached under bench/augment/out/,
# which is gitignored, and rendered again only when missing or when the settings change; 1–4 min
# a scene on 2 shared cores), then draws each augmentation with lumbra/three and the baselines in
# headless Chromium and scores them (bench/augment/run.ts): bench/results/augment.json,
# docs/augment.md's tables, docs/images/augment-fig5.png. BENCH_AUGMENT_FORCE=1 re-renders.
# Then the CIE clear-sky set (render_truth.py --sky cie12: the same scenes under the CIE type-12
# sky, sun renders reused; run.ts --set cie12: bench/results/augment-cie12.json), the shadow
# breakdown (bench/results/augment-shadow-breakdown.json) and Fig. 3 (docs/images/augment-fig3.png).
.PHONY: bench-augment
# (The stamps by name: this file is read before groundtruth.mk and browser.mk define them.)
bench-augment: install .venv/.groundtruth-stamp node_modules/.lumbra-chromium.stamp
	$(GT_ENV) $(GT_PYTHON) bench/augment/render_truth.py $(if $(BENCH_AUGMENT_FORCE),--force,)
	node --import tsx bench/augment/run.ts
	$(GT_ENV) $(GT_PYTHON) bench/augment/render_truth.py --sky cie12 $(if $(BENCH_AUGMENT_FORCE),--force,)
	node --import tsx bench/augment/run.ts --set cie12 --configs $(AUGMENT_CIE_CONFIGS)
	node --import tsx bench/augment/shadowBreakdown.ts
	node --import tsx bench/augment/fig3.ts

AUGMENT_CIE_CONFIGS := ground-albedo-bounce-environment-caster,ground-albedo-bounce-environment-caster-cie
