# Sourced by the shell-driven tests: check NAME COMMAND... records one JUnit test case (passed
# when the command succeeds), skip NAME REASON a skipped one, last_failed tells whether the last
# case failed; write_junit XML SUITE writes them and returns non-zero when one failed.
cases=()
xml_escape() { sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g'; }
check() {  # name, command...
  local name="$1"; shift
  local out
  if out="$("$@" 2>&1)"; then
    cases+=("<testcase classname=\"${JUNIT_SUITE:-script}\" name=\"$name\"/>")
    echo "PASS $name"
  else
    out="$(echo "$out" | tail -8 | xml_escape)"
    cases+=("<testcase classname=\"${JUNIT_SUITE:-script}\" name=\"$name\"><failure message=\"$name failed\">$out</failure></testcase>")
    echo "FAIL $name: $out"
  fi
}
skip() {  # name, reason
  cases+=("<testcase classname=\"${JUNIT_SUITE:-script}\" name=\"$1\"><skipped message=\"$(echo "$2" | xml_escape)\"/></testcase>")
  echo "SKIP $1: $2"
}
last_failed() { [[ "${cases[-1]}" == *"<failure"* ]]; }
write_junit() {  # xml, suite
  local xml="$1" suite="$2" failures=0 skipped=0 c
  for c in "${cases[@]}"; do
    [[ "$c" == *"<failure"* ]] && failures=$((failures + 1))
    [[ "$c" == *"<skipped"* ]] && skipped=$((skipped + 1))
  done
  mkdir -p "$(dirname "$xml")"
  {
    echo "<?xml version=\"1.0\" encoding=\"UTF-8\"?>"
    echo "<testsuite name=\"$suite\" tests=\"${#cases[@]}\" failures=\"$failures\" errors=\"0\" skipped=\"$skipped\">"
    printf '%s\n' "${cases[@]}"
    echo "</testsuite>"
  } > "$xml"
  [ "$failures" -eq 0 ]
}
# free_port: a TCP port no one listens on now (the kernel's pick), for a test's own ROS master, so
# that two runs of a test side by side (two worktrees, a developer's roscore) never share one.
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
