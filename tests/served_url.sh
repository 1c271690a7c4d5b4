# Shared by the tests that start `gesturelab study serve` (sourced): served_url FILE.
# The URL that a `gesturelab study serve` started in the background prints into FILE ("listening
# on URL"), once it has (waiting at most 10 s); empty when it never does.
served_url() {
  for _ in $(seq 100); do
    grep -q '^listening on' "$1" 2>/dev/null && break
    sleep 0.1
  done
  sed -n 's/^listening on //p' "$1"
}
