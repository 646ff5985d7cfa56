#!/usr/bin/env bash
# CI: the Python package. The wheel `maturin build --release` makes, installed into a fresh
# virtual environment with NumPy, pandas, pytest and matplotlib; its tests run against the
# command line built from the same sources (results equal to its files to the last bit).
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$(mktemp -d)/venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.9.4,<2" numpy pandas pytest matplotlib
rm -rf target/wheels
"$venv/bin/maturin" build --release --quiet -m python/Cargo.toml -o target/wheels -i "$venv/bin/python"
"$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps target/wheels/ascent-*.whl
cargo build --release --bin ascent
ASCENT_BIN="$PWD/target/release/ascent" "$venv/bin/python" -m pytest python/tests -q
# The oldest Python the package supports, where the machine has it (pyenv's 3.9): the same wheel
# (abi3) and tests, with the pandas and NumPy that Python gets.
old=""
for candidate in "$(command -v python3.9 || true)" "$(pyenv root 2>/dev/null || echo /nonexistent)"/versions/3.9*/bin/python3; do
    if [ -n "$candidate" ] && [ -x "$candidate" ] && "$candidate" -c 'import venv' 2>/dev/null; then
        old="$candidate"
        break
    fi
done
if [ -n "$old" ]; then
    echo "python.sh: the tests again on $("$old" --version)"
    venv39="$(mktemp -d)/venv39"
    "$old" -m venv "$venv39"
    "$venv39/bin/pip" install --quiet --disable-pip-version-check numpy pandas pytest matplotlib
    "$venv39/bin/pip" install --quiet --disable-pip-version-check --no-deps target/wheels/ascent-*.whl
    ASCENT_BIN="$PWD/target/release/ascent" "$venv39/bin/python" -m pytest python/tests -q
fi
