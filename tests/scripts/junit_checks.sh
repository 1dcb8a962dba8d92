# Sourced by the shell-driven tests: check NAME COMMAND... records one JUnit test case,
# write_junit XML SUITE writes them and returns non-zero when one failed.
cases=()
check() {  # name, command...
  local name="$1"; shift
  local out
  if out="$("$@" 2>&1)"; then
    cases+=("<testcase classname=\"${JUNIT_SUITE:-script}\" name=\"$name\"/>")
    echo "PASS $name"
  else
    out="$(echo "$out" | tail -8 | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g')"
    cases+=("<testcase classname=\"${JUNIT_SUITE:-script}\" name=\"$name\"><failure message=\"$name failed\">$out</failure></testcase>")
    echo "FAIL $name: $out"
  fi
}
write_junit() {  # xml, suite
  local xml="$1" suite="$2" failures=0 c
  for c in "${cases[@]}"; do [[ "$c" == *"<failure"* ]] && failures=$((failures + 1)); done
  mkdir -p "$(dirname "$xml")"
  {
    echo "<?xml version=\"1.0\" encoding=\"UTF-8\"?>"
    echo "<testsuite name=\"$suite\" tests=\"${#cases[@]}\" failures=\"$failures\" errors=\"0\">"
    printf '%s\n' "${cases[@]}"
    echo "</testsuite>"
  } > "$xml"
  [ "$failures" -eq 0 ]
}
