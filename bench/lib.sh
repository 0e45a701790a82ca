# Shared by the benchmark scripts (bench/run.sh, bench/load.sh); sourced, not run.

# bench_start_server WORK CONFIG [ARGS...]: starts $server (fleetslam-server) with CONFIG in plain text on a free
# loopback port, its log in WORK/server.log and its state in WORK/state, and waits for it to be ready. Sets
# server_pid and addr; exits the script if the server dies or is not ready within 30 s.
bench_start_server() {
  local work="$1" config="$2"
  shift 2
  rm -f "$work/addr"
  "$server" --config "$config" --insecure --listen 127.0.0.1:0 --ready-file "$work/addr" --state-dir "$work/state" \
    "$@" > "$work/server.log" 2>&1 &
  server_pid=$!
  for _ in $(seq 1 300); do
    [[ -s "$work/addr" ]] && break
    kill -0 "$server_pid" 2>/dev/null || { echo "$0: the server exited; see $work/server.log" >&2; exit 1; }
    sleep 0.1
  done
  [[ -s "$work/addr" ]] || { echo "$0: the server did not become ready" >&2; exit 1; }
  addr=$(cat "$work/addr")
}

# bench_cpu_ticks PID: the process's user + system time in clock ticks (getconf CLK_TCK per second).
bench_cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }  # fields after the comm field

# bench_status_kb PID FIELD: a field of /proc/PID/status in kB (VmRSS, VmHWM).
bench_status_kb() { awk -v field="$2:" '$1 == field {print $2}' "/proc/$1/status"; }
