#!/bin/sh
# Renders omni's HTML reports in a real headless browser and checks what a reader sees:
# a PNG screenshot of each page, and its DOM (after parsing) free of <merror> and of raw
# LaTeX (a backslash command such as \frac or \nu, which would mean a formula was not turned
# into MathML). Installs Debian's chromium when it is missing (apt-get; root or sudo).
# Not part of the test command: it needs a browser and a network mirror once.
#
# usage: scripts/render_html.sh OUT_DIR PAGE.html [PAGE.html ...]
#        scripts/render_html.sh OUT_DIR            (renders the two reference pages)
set -eu

out=${1:?usage: scripts/render_html.sh OUT_DIR [PAGE.html ...]}
shift
mkdir -p "$out"

browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y chromium
    browser=$(command -v chromium)
fi

if [ $# -eq 0 ]; then
    # The reference pages: the §1 derivation and the §2 linearization on ν₂ = v.
    omni=${OMNI:-target/release/omni}
    [ -x "$omni" ] || cargo build --release
    "$omni" derive omniwheel --format html > "$out/derive-omniwheel.html"
    "$omni" linearize omniwheel-friction --at "nu1=0, nu2=v, nu3=0" --format html \
        > "$out/linearize-omniwheel-friction.html"
    set -- "$out/derive-omniwheel.html" "$out/linearize-omniwheel-friction.html"
fi

status=0
for page in "$@"; do
    name=$(basename "$page" .html)
    abs=$(cd "$(dirname "$page")" && pwd)/$(basename "$page")
    flags="--headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run"
    # shellcheck disable=SC2086
    "$browser" $flags --window-size=1200,${HEIGHT:-2400} \
        --screenshot="$out/$name.png" "file://$abs" 2>/dev/null
    # shellcheck disable=SC2086
    "$browser" $flags --dump-dom "file://$abs" 2>/dev/null > "$out/$name.dom.html"
    maths=$(grep -o '<math' "$out/$name.dom.html" | wc -l)
    merrors=$(grep -c '<merror' "$out/$name.dom.html" || true)
    # A quotation of the source text as printed (the verifier's <pre class="source">) is
    # LaTeX on purpose: it is the claim's text, not a formula omni renders.
    latex=$(grep -v 'class="source"' "$out/$name.dom.html" |
        grep -cE '\\(frac|left|right|mathbf|nu|lambda|Lambda|sqrt|cos|sin|dot|begin|text)' ||
        true)
    echo "$page: $maths formulas, $merrors <merror>, $latex lines with raw LaTeX -> $out/$name.png"
    if [ "$maths" -eq 0 ] || [ "$merrors" -ne 0 ] || [ "$latex" -ne 0 ]; then
        status=1
    fi
done
exit $status
