#!/usr/bin/env bash
# Builds the browser workspace into web/dist/ (index.html, relieflab_web.js, relieflab_web_bg.wasm):
# a static folder any web server can host. Needs the wasm32 target and the wasm-bindgen CLI
# at the version web/Cargo.toml pins; both are installed here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^wasm-bindgen = "=\(.*\)"$/\1/p' web/Cargo.toml)
[ -n "$version" ] || { echo "web/Cargo.toml pins no wasm-bindgen version"; exit 1; }
rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
if ! wasm-bindgen --version 2>/dev/null | grep -q " $version\$"; then
    echo "installing wasm-bindgen-cli $version (a few minutes, once)"
    cargo install wasm-bindgen-cli --version "$version"
fi
cargo build -p relieflab-web --target wasm32-unknown-unknown --release
rm -rf web/dist
mkdir -p web/dist
wasm-bindgen --target web --no-typescript --out-dir web/dist target/wasm32-unknown-unknown/release/relieflab_web.wasm
cp web/index.html web/dist/
echo "web/dist: $(du -sh web/dist | cut -f1) — serve it with web/serve.sh"
