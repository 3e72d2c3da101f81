# shellcheck shell=bash
# Sourced by the reproduce_* scripts that run a list of named evaluations (reproduce_rankers.sh,
# reproduce_steps.sh). Set RUN_LIST_TAG first: it prefixes the timing lines.
# is_wanted NAME [WANTED ...]: true when no names were asked for, or NAME is one of them.
is_wanted() {
  local name=$1
  shift
  [ $# -eq 0 ] && return 0
  case " $* " in *" $name "*) return 0 ;; esac
  return 1
}
# timed LABEL CMD ...: runs CMD, then prints "[$RUN_LIST_TAG] LABEL: N s".
timed() { local label=$1; shift; local t0=$SECONDS; "$@"; echo "[${RUN_LIST_TAG:-run}] $label: $((SECONDS - t0)) s"; }
