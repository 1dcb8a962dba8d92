# ncs format [--check]: the C++ style (.clang-format) (sourced by launch_scripts/ncs).

# The C++ files of the repository that the style covers (.clang-format): every tracked .cpp/.h.
format_files() {
  git -C "$ROOT" ls-files -- '*.cpp' '*.h' | sed "s|^|$ROOT/|"
}

# ncs format [--check] (docs/testing.md "Style"): Debian's clang-format, the repository's
# .clang-format; --check changes nothing and exits 1 when a file is not formatted or a line is
# longer than the column limit (clang-format cannot break every line: a long literal or comment).
cmd_format() {
  local check=0
  case "${1:-}" in
    "") ;;
    --check) check=1 ;;
    -h|--help) echo "ncs format [--check]: clang-format every C++ file (--check: report, change nothing)"; return 0 ;;
    *) die_usage "format: unknown option '$1' (ncs format [--check])" ;;
  esac
  command -v clang-format >/dev/null || cmd_setup
  local files=() f bad=0 long
  mapfile -t files < <(format_files)
  [ ${#files[@]} -gt 0 ] || die "format: no C++ files found (not a git checkout?)"
  if [ "$check" -eq 0 ]; then
    clang-format -i "${files[@]}"
    log "formatted ${#files[@]} files"
    return 0
  fi
  for f in "${files[@]}"; do
    if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
      echo "not formatted: ${f#$ROOT/} (ncs format fixes it)"; bad=1
    fi
  done
  long="$("$PY" "$ROOT/launch_scripts/scripts/long_lines.py" 100 "${files[@]}")"
  if [ -n "$long" ]; then echo "${long//$ROOT\//}"; bad=1; fi
  [ "$bad" -eq 0 ] && log "format: ${#files[@]} files formatted, no line over 100 columns"
  return $bad
}
