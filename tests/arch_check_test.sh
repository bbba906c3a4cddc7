#!/bin/sh
# The start-up check of -DACUAV_ARCH builds (src/arch_check.cpp), on a probe built with the check
# for x86-64-v4 (AVX-512 F, BW, CD, DQ, VL). Usage: arch_check_test.sh PROBE
# References, independent of the compiler's CPU detection that the check uses:
#  - valgrind emulates a CPU without AVX-512, so under valgrind the probe must stop before main()
#    with status 1 and the message that names the level (skipped, status 77, without valgrind);
#  - natively, the flags of /proc/cpuinfo decide: all five avx512 flags -> main runs (status 0),
#    any missing -> status 1 and the message.
set -u
probe=${1:?usage: $0 PROBE}
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
expect() {  # expect STATUS(0|1) LABEL COMMAND...
  want=$1 label=$2; shift 2
  "$@" >"$out" 2>"$err"
  rc=$?
  if [ "$want" = 0 ]; then
    [ $rc -eq 0 ] || fail "$label: status $rc, expected 0"
    grep -q "main reached" "$out" || fail "$label: main() did not run"
  else
    [ $rc -eq 1 ] || fail "$label: status $rc, expected 1"
    grep -q "main reached" "$out" && fail "$label: main() ran on a CPU without the level"
    grep -q "configured with -DACUAV_ARCH=x86-64-v4 and needs a CPU" "$err" || fail "$label: no message naming the level"
  fi
  echo "ok: $label (status $rc)"
}
native=1
for f in avx512f avx512bw avx512cd avx512dq avx512vl; do
  grep -qw "$f" /proc/cpuinfo || native=0
done
if [ $native = 1 ]; then expect 0 "native, /proc/cpuinfo has AVX-512" "$probe"
else expect 1 "native, /proc/cpuinfo lacks AVX-512" "$probe"; fi
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind not found: the emulated-CPU half is skipped"
  exit 77
fi
expect 1 "under valgrind (no AVX-512)" valgrind -q "$probe"
