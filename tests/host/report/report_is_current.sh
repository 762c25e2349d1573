#!/bin/sh
# The committed docs/paper-reproduction.md (and its figures) must be what obsctl report
# writes today: the test reruns the command the file's own banner names and compares byte
# for byte. The banner names its inputs by paths relative to the repository root, with the
# build in build/, so the run happens in a scratch folder where those paths lead to this
# source tree and this build, whatever folder the build lives in.
# Usage: report_is_current.sh SOURCE_DIR BINARY_DIR OBSCTL
set -eu
src=$1
bin=$2
obsctl=$3
doc=$src/docs/paper-reproduction.md

args=$(sed -n 's/^> `obsctl report -o docs \(.*\)`$/\1/p' "$doc")
[ -n "$args" ] || { echo "$doc: no 'obsctl report -o docs ...' command in its banner" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$src/specs" "$work/specs"
ln -s "$bin" "$work/build"
mkdir "$work/out"
cd "$work"
# shellcheck disable=SC2086 # the banner's arguments are words, none with blanks
"$obsctl" report -o out $args > report.log 2>&1 || { cat report.log >&2; exit 1; }

sed 's|^> `obsctl report -o out |> `obsctl report -o docs |' out/paper-reproduction.md > regenerated.md
stale=0
if ! cmp -s regenerated.md "$doc"; then
  echo "docs/paper-reproduction.md is stale: regenerate it with the command in its banner. Difference:" >&2
  diff "$doc" regenerated.md | head -40 >&2
  stale=1
fi
(cd out/paper-reproduction && ls) > figures.new
(cd "$src/docs/paper-reproduction" && ls) > figures.old
if ! cmp -s figures.new figures.old; then
  echo "docs/paper-reproduction/: the figures written differ from the ones committed:" >&2
  diff figures.old figures.new >&2
  stale=1
fi
for f in $(cat figures.new); do
  [ -f "$src/docs/paper-reproduction/$f" ] && ! cmp -s "out/paper-reproduction/$f" "$src/docs/paper-reproduction/$f" &&
    { echo "docs/paper-reproduction/$f is stale" >&2; stale=1; }
done
exit $stale
