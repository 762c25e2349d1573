# Sourced by the tests of a firmware build that must be refused, whose arguments are
# SOURCE_DIR OBSCTL WORK_DIR.
set -u
src=$1
obsctl=$2
work=$3

# build_must_fail SPEC SET WHAT: the build of SPEC with the keys SET fails (WHAT names it in
# the message when it does not); its log is "$work/make.log", its last lines are shown.
build_must_fail() {
  rm -rf "$work"
  mkdir -p "$work"
  if make --no-print-directory -f "$src/Makefile.avr" OBSCTL="$obsctl" BUILD_DIR="$work/build" \
       SPEC="$1" SET="$2" > "$work/make.log" 2>&1; then
    echo "$3 succeeded; it must be refused"
    exit 1
  fi
  grep -v '^avr-gcc' "$work/make.log" | tail -3
}

# nothing_left FILE...: none of these build outputs is left behind.
nothing_left() {
  for f in "$@"; do
    if [ -e "$work/build/$f" ]; then
      echo "a refused build left $f behind"
      exit 1
    fi
  done
  echo "refused as it should be"
}
