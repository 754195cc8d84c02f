#!/usr/bin/env bash
# Installs the browser test's npm packages reproducibly: `npm ci` from the committed lockfile into
# the build tree (the source tree stays clean). Skipped when the same lockfile is already installed.
set -euo pipefail
src="$1"; dst="$2"
mkdir -p "$dst"
if [ -d "$dst/node_modules/playwright-core" ] && cmp -s "$src/package-lock.json" "$dst/package-lock.json"; then
  echo "npm_ci: up to date ($dst)"; exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$dst/"
cd "$dst"
npm ci --no-audit --no-fund --loglevel=error
test -f node_modules/playwright-core/package.json
echo "npm_ci: installed playwright-core $(node -p "require('./node_modules/playwright-core/package.json').version")"
