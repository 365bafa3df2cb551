#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace, the web app's unit tests, and the
# studio's end-to-end tests in headless Chromium. Installs what a fresh machine lacks
# (Debian's chromium, the web app's npm packages, PyPI's eclipse-zenoh) first.
set -euo pipefail
cd "$(dirname "$0")/.."

# A web app that fails to build must fail the tests, not be replaced by a placeholder.
export FLEXTEAM_REQUIRE_WEB=1

if [ ! -x /usr/bin/chromium ]; then
    echo "== installing Debian's chromium for the end-to-end tests"
    if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
fi

echo "== npm ci (web/)"
(cd web && npm ci --no-audit --no-fund --loglevel=error)

# The Python hardware agent's test (crates/flexteam-cli/tests/python_agent.rs) needs PyPI's
# Zenoh bindings, in the release the Rust crates use; here it must run, not be skipped.
if ! python3 -c "import zenoh" 2>/dev/null; then
    echo "== installing PyPI's eclipse-zenoh for the Python agent's test"
    python3 -m pip install --quiet 'eclipse-zenoh==1.10.2'
fi
export FLEXTEAM_REQUIRE_PYTHON=1

echo "== cargo test --workspace --locked"
cargo test --workspace --locked

echo "== web unit tests (vitest)"
(cd web && npm test)

echo "== studio end-to-end tests (headless chromium, release server)"
cargo build --release --locked --bin flexteam
(cd web && FLEXTEAM_BIN=../target/release/flexteam npm run e2e)
