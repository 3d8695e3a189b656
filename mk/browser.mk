# Browser tests (test/three/*.test.ts and anything else built on test/browser/harness.ts) drive
# Debian's chromium through playwright-core, with WebGL2 on SwiftShader; no browser is downloaded.
# This appends a set-up step to SETUP that installs the chromium package when it is missing
# (as root, on Debian), so `make test` works on a fresh machine. `make bench-render` times the
# renderer (bench/render.bench.ts).
.PHONY: bench-sampling browser-setup bench-render

CHROMIUM_STAMP := node_modules/.lumbra-chromium.stamp
SETUP += $(CHROMIUM_STAMP)

browser-setup: $(CHROMIUM_STAMP)

$(CHROMIUM_STAMP):
	command -v chromium || (apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y chromium)
	@mkdir -p $(dir $@) && touch $@

bench-render: install $(CHROMIUM_STAMP)
	node --import tsx bench/render.bench.ts

bench-sampling: install $(CHROMIUM_STAMP)
	node --import tsx bench/sampling.bench.ts
