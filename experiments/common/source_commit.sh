#!/usr/bin/env bash
# Prints the commit the sources are at, as `git describe --always --abbrev=12`, with "-dirty"
# when a tracked file outside results/ differs from it. results/ is left out because the
# commands that record this write there: a clean tree regenerating its own results is still
# the clean commit. Prints "unknown" outside a git checkout.
set -uo pipefail
cd "${1:-$(dirname "$0")/../..}" || exit 1
commit=$(git describe --always --abbrev=12 2>/dev/null) || {
  echo unknown
  exit 0
}
git diff --quiet HEAD -- . ':(exclude)results' 2>/dev/null || commit+=-dirty
echo "$commit"
