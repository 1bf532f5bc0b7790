#!/usr/bin/env bash
# Regenerates every figure the README and docs show, with the commands that made them.
# Run from anywhere: `bash docs/figures/regenerate.sh` (builds the release binary first).
# tests/repo_rules.rs checks that every image the docs show is written here.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p qzs-cli
qzs_cont="${CARGO_TARGET_DIR:-target}/release/qzs-cont"
out=docs/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for n in 2 3 4 5; do
    "$qzs_cont" figure "$n" --out "$out" > /dev/null
done
"$qzs_cont" trace --from 0.01 --to 10 --compare-linear --plot "$out/trace-example.svg" > /dev/null
"$qzs_cont" trace --from 0.01 --to 10 --compare-linear --plot "$out/trace-example.png" > /dev/null
"$qzs_cont" trace --from 0.01 --to 10 --zeta 0.01 --dof Fz,Mz --validate 200 \
    --out "$tmp/zeta001.json" --plot "$out/trace-zeta001.png" > /dev/null
# README "Your own system": the two-mass chain of data/models/two_dof.toml.
"$qzs_cont" trace --model-file data/models/two_dof.toml --from 0.2 --to 3 --harmonics 1 \
    --no-stability --plot "$out/two_dof.svg" > /dev/null
# The same trace as the interactive page (redrawn from its JSON: no second computation).
"$qzs_cont" plot "$tmp/zeta001.json" --dof Fz,Mz --out "$out/trace-zeta001.html"
"$qzs_cont" map --at-eta 0.01,0.1 --plot "$out/map.png" > /dev/null
# README "From Python": python/examples/duffing.py, where the package and matplotlib are installed
# (pip install ./python matplotlib).
if python3 -c "import qzscont, matplotlib" 2>/dev/null; then
    python3 python/examples/duffing.py "$out/python-duffing.png" > /dev/null
else
    echo "python-duffing.png not remade: qzscont or matplotlib is not installed" >&2
fi
echo "regenerated: $(ls "$out" | grep -v regenerate.sh | tr '\n' ' ')"
