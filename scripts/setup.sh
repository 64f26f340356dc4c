#!/usr/bin/env bash
# lumen set-up: installs what is missing (Debian 12 packages), builds, then
#   scripts/setup.sh demo  -> runs the main job on the bundled default case (cases/default)
#   scripts/setup.sh test  -> runs the whole test suite (release build, then ASan+UBSan build)
# Extra modes: deps, build, bench.  Run as root (or with sudo) on Debian 12.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
mode=${1:-demo}

packages=(build-essential pkg-config meson ninja-build petsc-dev libvtk9-dev libopenvdb-dev libtbb-dev
          libtet1.5-dev tetgen python3-meshio python3-scipy python3-numpy)

deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    local SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
  blas_openblas
}

# OpenBLAS (serial) for the solver benchmark: bench/solver_bench.sh loads it for lumen's MUMPS and FreeFEM++'s
# UMFPACK alike through LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-serial.  Installed after the rest and
# without changing the system-wide BLAS/LAPACK: the package's postinst would make it the default alternative
# (priority 90 over the reference BLAS's 10), so the alternatives are set back to what they were before.
blas_openblas() {
  local p=libopenblas0-serial SUDO="" a
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && return 0
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  local alts=(libblas.so.3-x86_64-linux-gnu liblapack.so.3-x86_64-linux-gnu) before=()
  for a in "${alts[@]}"; do before+=("$(update-alternatives --query "$a" 2>/dev/null | awk '/^Value:/ {print $2}')"); done
  echo "setup: installing $p (for bench/solver_bench.sh; the system BLAS stays as it is)"
  $SUDO apt-get update -q > /dev/null || true
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "$p" || { echo "setup: $p not installed; the solver bench uses the system BLAS"; return 0; }
  for i in "${!alts[@]}"; do
    [ -n "${before[$i]}" ] || continue
    [ "$(update-alternatives --query "${alts[$i]}" 2>/dev/null | awk '/^Value:/ {print $2}')" = "${before[$i]}" ] || $SUDO update-alternatives --set "${alts[$i]}" "${before[$i]}"
  done
}

build() {
  [ -f build/build.ninja ] || meson setup build --buildtype=release
  ninja -C build
}

build_asan() {
  [ -f build-asan/build.ninja ] || meson setup build-asan --buildtype=debug -Db_sanitize=address,undefined -Db_lundef=false
  ninja -C build-asan
}

run_suite() { # dir label
  local dir=$1 label=$2 rc=0
  meson test -C "$dir" --no-rebuild --print-errorlogs --num-processes 2 "${@:3}" > "$dir/test-output.txt" 2>&1 || rc=$?
  tail -n 25 "$dir/test-output.txt"
  python3 - "$dir/meson-logs/testlog.json" "$label" <<'PY'
import json, sys
ok = bad = skip = 0
for line in open(sys.argv[1]):
    r = json.loads(line)
    if r["result"] in ("OK", "EXPECTEDFAIL"): ok += 1
    elif r["result"] == "SKIP": skip += 1
    else:
        bad += 1
        print("failed:", sys.argv[2], r["name"], r["result"])
print(f"{sys.argv[2]}: {ok} passed, {bad} failed" + (f", {skip} skipped" if skip else ""))
PY
  return $rc
}

case "$mode" in
  deps) deps ;;
  build) deps; build ;;
  demo)
    deps; build
    bash cases/default/run.sh build/lumen out/default
    ;;
  longtest)
    deps; build
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    run_suite build long --suite long
    ;;
  test)
    deps; build
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    rc=0
    # suite 'long' (solver_arch_iterative_2450/_3000: the arch phantom at Re 450, 2-4 CPU min each) runs with `scripts/setup.sh longtest`
    run_suite build release --no-suite long || rc=1
    build_asan
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      run_suite build-asan sanitizers --suite asan --timeout-multiplier 4 || rc=1
    python3 - build/meson-logs/testlog.json build-asan/meson-logs/testlog.json <<'PY'
import json, sys
ok = bad = 0
for f in sys.argv[1:]:
    for line in open(f):
        r = json.loads(line)
        if r["result"] in ("OK", "EXPECTEDFAIL", "SKIP"): ok += r["result"] != "SKIP"
        else: bad += 1
print(f"{ok} passed, {bad} failed")
PY
    exit $rc
    ;;
  bench) deps; build; bash bench/run_all.sh ;;
  *) echo "usage: scripts/setup.sh demo|test|longtest|deps|build|bench" >&2; exit 2 ;;
esac
