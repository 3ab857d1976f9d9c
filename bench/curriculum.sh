#!/usr/bin/env bash
# The MiniGrid curriculum with and without earlier skills; writes bench/curriculum.md.
# Usage: bench/curriculum.sh [DIR]   (from the repository's root; builds the release binary)
# DIR: where the run with the curriculum writes its programs and library (default: a temporary
# folder); `programs/minigrid` is the committed one (`bench/curriculum.sh programs/minigrid`).
set -euo pipefail
cargo build --release --quiet
bin=target/release/regusc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  echo "# The MiniGrid curriculum (\`regusc curriculum\`)"
  echo
  echo "Written by \`bench/curriculum.sh\` on $(nproc) cores, $(date -u +%Y-%m-%d). Each task is searched"
  echo "with the budget of \`programs/minigrid/curriculum.json\`; \`success\` is on the artifact's"
  echo "acceptance seeds 1..999. \`--keep-going\` lets a task whose program solves its search seeds"
  echo "but not every evaluation seed hand its skill on; an unsolved task ends the curriculum (not"
  echo "with \`--no-curriculum\`, where no task needs another's skill)."
  echo
  echo "## With the curriculum (earlier skills as actions, \`start\` from earlier programs)"
  echo
  with=${1:-$work/with}
  "$bin" curriculum programs/minigrid/curriculum.json --fresh --keep-going --out "$with" 2>/dev/null || true
  echo
  echo "## Without (\`--no-curriculum\`)"
  echo
  "$bin" curriculum programs/minigrid/curriculum.json --keep-going --no-curriculum --out "$work/without" 2>/dev/null || true
} > bench/curriculum.md
cat bench/curriculum.md
