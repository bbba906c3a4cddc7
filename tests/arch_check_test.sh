#!/bin/sh
# The start-up check of -DACUAV_ARCH builds (src/arch_check.cpp), on two probes: the check for
# x86-64-v3 and for x86-64-v4, each in front of a main() that prints one line.
# Usage: arch_check_test.sh PROBE_V3 PROBE_V4
# References, independent of the CPUID reading that the check does:
#  - natively, the flags of /proc/cpuinfo (the kernel's reading) decide: all of a level's flags
#    -> main runs (status 0), any missing -> status 1 and the message that names the level;
#  - valgrind emulates a CPU with AVX2, FMA, BMI2 (it runs the v3 build's binaries) and without
#    AVX-512: under valgrind the v3 probe must run and the v4 probe must stop before main()
#    (skipped, status 77, without valgrind).
set -u
v3=${1:?usage: $0 PROBE_V3 PROBE_V4}
v4=${2:?usage: $0 PROBE_V3 PROBE_V4}
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
expect() {  # expect STATUS(0|1) LEVEL LABEL COMMAND...
  want=$1 level=$2 label=$3; shift 3
  "$@" >"$out" 2>"$err"
  rc=$?
  if [ "$want" = 0 ]; then
    [ $rc -eq 0 ] || fail "$label: status $rc, expected 0"
    grep -q "main reached" "$out" || fail "$label: main() did not run"
  else
    [ $rc -eq 1 ] || fail "$label: status $rc, expected 1"
    grep -q "main reached" "$out" && fail "$label: main() ran on a CPU without the level"
    grep -q "configured with -DACUAV_ARCH=x86-64-v$level and needs a CPU" "$err" || fail "$label: no message naming the level"
  fi
  echo "ok: $label (status $rc)"
}
has_flags() {  # has_flags FLAG...: every flag in /proc/cpuinfo
  for f in "$@"; do grep -qw "$f" /proc/cpuinfo || return 1; done
}
# (LZCNT is left out: the kernel lists it as "abm", and on some virtual machines, this one
# included, not at all although CPUID has it.)
v3_flags="pni ssse3 sse4_1 sse4_2 popcnt cx16 lahf_lm avx avx2 fma bmi1 bmi2 movbe f16c"
v4_flags="$v3_flags avx512f avx512bw avx512cd avx512dq avx512vl"
# shellcheck disable=SC2086  # the lists split into words on purpose
if has_flags $v3_flags; then expect 0 3 "v3 probe, native, /proc/cpuinfo has x86-64-v3" "$v3"
else expect 1 3 "v3 probe, native, /proc/cpuinfo lacks part of x86-64-v3" "$v3"; fi
# shellcheck disable=SC2086
if has_flags $v4_flags; then expect 0 4 "v4 probe, native, /proc/cpuinfo has x86-64-v4" "$v4"
else expect 1 4 "v4 probe, native, /proc/cpuinfo lacks part of x86-64-v4" "$v4"; fi
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind not found: the emulated-CPU half is skipped"
  exit 77
fi
expect 0 3 "v3 probe under valgrind (AVX2, FMA)" valgrind -q "$v3"
expect 1 4 "v4 probe under valgrind (no AVX-512)" valgrind -q "$v4"
