#!/bin/sh
# Runs a command and checks what LeakSanitizer said about it:
#   check_leak_report.sh clean CMD...          exit status 0 and no leak report
#   check_leak_report.sh leak PATTERN CMD...   a leak report whose stacks match PATTERN (grep -E),
#                                              and a non-zero exit status
# Exit status 77 (skipped) when CMD exits 77.
set -u
expect=$1
shift
pattern=
if [ "$expect" = leak ]; then
  pattern=$1
  shift
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$@" >"$log" 2>&1
status=$?
cat "$log"
if [ "$status" -eq 77 ]; then
  exit 77
fi
reported=no
if grep -q 'LeakSanitizer: detected memory leaks' "$log"; then reported=yes; fi
case $expect in
  clean)
    if [ "$status" -ne 0 ] || [ "$reported" = yes ]; then
      echo "check_leak_report: expected a clean run, got exit status $status and leak report: $reported"
      exit 1
    fi ;;
  leak)
    if [ "$reported" = no ] || [ "$status" -eq 0 ]; then
      echo "check_leak_report: expected a leak report and a failure, got exit status $status and leak report: $reported"
      exit 1
    fi
    if ! grep -Eq -- "$pattern" "$log"; then
      echo "check_leak_report: the leak report does not match '$pattern'"
      exit 1
    fi ;;
  *)
    echo "check_leak_report: unknown expectation '$expect'"
    exit 2 ;;
esac
exit 0
