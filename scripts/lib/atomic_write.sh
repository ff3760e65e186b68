# Sourced by Hion's bash scripts: every file they write goes through
# examples/experiments/atomic_write.py (issue #27), never `>`, `>>` or `tee` on the final name.
# The contents go to a temporary file created exclusively next to the name, which is then renamed
# over it: a link planted at the name is replaced, never followed, and a file planted there lends
# neither its mode nor its owner. What a command prints is first kept in a file of mktemp's
# (created exclusively, mode 0600), so that its bytes are written as they are, and a result is
# written only when the command succeeds.
#
#   . "$repo/scripts/lib/atomic_write.sh"
#   write_file FILE < CONTENTS
#   write_output FILE COMMAND [ARG...]      # COMMAND's standard output, when it succeeds
#   show_and_write FILE COMMAND [ARG...]    # the same, also shown as it comes (what tee did)
#   write_log LOG COMMAND [ARG...]          # standard output and error, success or not
# Each returns the status of COMMAND (or of the write, when that fails). FILE's folder must exist.
# A shell function given as COMMAND runs with `set -e` off (it is run as `COMMAND || ...`): it
# must return its own failures.

hion_atomic_writer=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../examples/experiments" && pwd)/atomic_write.py

write_file() { python3 "$hion_atomic_writer" "$1"; }

# _write_captured MODE FILE COMMAND...: the body of the three below (MODE: output, show, log).
_write_captured() {
  local mode=$1 file=$2 captured status=0 pipe
  shift 2
  captured=$(mktemp) || return
  case $mode in
    output) "$@" > "$captured" || status=$? ;;
    show)
      { "$@" | tee "$captured"; pipe=("${PIPESTATUS[@]}"); } || true
      status=${pipe[0]}
      [ "$status" -ne 0 ] || [ "${pipe[1]}" -eq 0 ] || status=1 ;;
    log) "$@" > "$captured" 2>&1 || status=$? ;;
  esac
  if [ "$status" -eq 0 ] || [ "$mode" = log ]; then
    write_file "$file" < "$captured" || { [ "$status" -ne 0 ] || status=1; }
  fi
  rm -f "$captured"
  return "$status"
}
write_output() { _write_captured output "$@"; }
show_and_write() { _write_captured show "$@"; }
write_log() { _write_captured log "$@"; }
