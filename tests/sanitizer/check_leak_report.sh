#!/bin/sh
# Runs a command and checks what LeakSanitizer said about it:
#   check_leak_report.sh clean -- CMD...              exit status 0 and no leak report
#   check_leak_report.sh leak PATTERN... -- CMD...    a leak report that matches every PATTERN
#                                                     (grep -E), and a non-zero exit status
# Exit status 77 (skipped) when CMD exits 77; 2 when called wrongly or when leak detection is
# off in ASAN_OPTIONS (a clean run would prove nothing then).
set -u
usage() {
  echo "usage: check_leak_report.sh clean -- CMD... | leak PATTERN... -- CMD..." >&2
  exit 2
}
[ $# -ge 1 ] || usage
expect=$1
shift
patterns=$(mktemp)
log=$(mktemp)
trap 'rm -f "$patterns" "$log"' EXIT
while [ $# -gt 0 ] && [ "$1" != -- ]; do
  printf '%s\n' "$1" >>"$patterns"
  shift
done
[ $# -ge 2 ] || usage
shift
case $expect in
  clean) [ ! -s "$patterns" ] || usage ;;
  leak) [ -s "$patterns" ] || usage ;;
  *) usage ;;
esac
case ${ASAN_OPTIONS:-} in
  *detect_leaks=0*)
    echo "check_leak_report: ASAN_OPTIONS turns leak detection off (${ASAN_OPTIONS}); run through the test preset" >&2
    exit 2 ;;
esac

"$@" >"$log" 2>&1
status=$?
cat "$log"
if [ "$status" -eq 77 ]; then
  exit 77
fi
reported=no
if grep -q 'LeakSanitizer: detected memory leaks' "$log"; then reported=yes; fi
if [ "$expect" = clean ]; then
  if [ "$status" -ne 0 ] || [ "$reported" = yes ]; then
    echo "check_leak_report: expected a clean run, got exit status $status and leak report: $reported"
    exit 1
  fi
  exit 0
fi
if [ "$reported" = no ] || [ "$status" -eq 0 ]; then
  echo "check_leak_report: expected a leak report and a failure, got exit status $status and leak report: $reported"
  exit 1
fi
while IFS= read -r pattern; do
  if ! grep -Eq -- "$pattern" "$log"; then
    echo "check_leak_report: the leak report does not match '$pattern'"
    exit 1
  fi
done <"$patterns"
exit 0
