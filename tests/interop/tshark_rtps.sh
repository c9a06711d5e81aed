#!/usr/bin/env bash
# Interop: Wireshark's RTPS dissector reads the cell's traffic. The real services (cell-sim,
# cell-sensor, cell-motion, cell-force) run on a private DDS domain with the default one-host
# profile (deploy/dds/profiles.xml: UDPv4 on 127.0.0.1, discovery unicast to the participant
# indices 0..31) while dumpcap captures the loopback, the capture filter limited to that
# domain's ports. tshark then reads the capture and must find:
#   1. the topics cell/sensor/wrench and cell/robot/state (and whatever else is listed in
#      $expected_topics) in the endpoint discovery data (DATA(w)/DATA(r), SEDP writers
#      0x000003c2/0x000004c2, parameter PID_TOPIC_NAME);
#   2. at least $min_data DATA submessages (id 0x15) from the wrench writer announced there
#      (its GUID prefix in the RTPS header, its entity id as writerId);
#   3. the wrench samples' serialized payload of one constant, non-zero length.
# On failure it prints what it found and exits 1; 77 (skipped) only where this user may not
# capture on the loopback.
#
#   tshark_rtps.sh BIN_DIR SOURCE_DIR [DOMAIN]
# BIN_DIR holds the services; DOMAIN defaults to $CELL_TEST_DOMAIN, else 221. The
# other multi-process tests take their private domains from 1..200 (pid-derived), so 221 is
# never theirs; its ports (62650-62899) are also above Linux's ephemeral port range (32768-60999)
# that the senders' sockets bind to.
set -euo pipefail
[[ $# -ge 2 && $# -le 3 ]] || { echo "usage: $0 BIN_DIR SOURCE_DIR [DOMAIN]" >&2; exit 2; }
bin="$(cd "$1" && pwd)"
src="$(cd "$2" && pwd)"
domain="${3:-${CELL_TEST_DOMAIN:-221}}"
if ! [[ "$domain" =~ ^[0-9]{1,3}$ ]] || ((10#$domain > 232)); then
  echo "DOMAIN must be 0..232 (Fast DDS's limit), not '$domain'" >&2
  exit 2
fi
domain=$((10#$domain))

expected_topics=(cell/sensor/wrench cell/robot/state cell/robot/command cell/sim/ft_raw)
wrench_topic=cell/sensor/wrench
min_data=100
capture_s=3     # captured after the cell is ready: about 1000 wrench samples per second per reader
ready_s=60
t0=$SECONDS

# RTPS well-known ports (RTPS 2.x, 9.6.1; Fast DDS defaults): PB + DG*domain + offset,
# PB=7400, DG=250; d0=0 (discovery multicast), d1=10 (discovery unicast), d2=1 (user multicast),
# d3=11 (user unicast), PG=2 per participant index. Every port of a domain lies in its block
# of DG=250 ports, and every RTPS datagram goes *to* one of them (the senders' source ports
# are ephemeral): "udp dst portrange" catches this domain and nothing of another.
port_base=$((7400 + 250 * domain))
port_last=$((port_base + 249 > 65535 ? 65535 : port_base + 249))
capture_filter="udp dst portrange $port_base-$port_last"

skip() { echo "SKIPPED: $*"; exit 77; }
note() { printf '[%3ds] %s\n' $((SECONDS - t0)) "$*"; }
dump_logs() {
  local f
  for f in "$work"/*.log; do
    [[ -e "$f" ]] || continue
    echo "--- ${f##*/} (last lines)"
    tail -15 "$f"
  done
}
fail() { echo "FAILED: $*"; dump_logs; exit 1; }

for b in cell-sim cell-sensor cell-motion cell-force; do
  [[ -x "$bin/$b" ]] || { echo "FAILED: $bin/$b not built"; exit 1; }
done
for t in tshark dumpcap; do
  command -v "$t" >/dev/null || { echo "FAILED: $t not installed (scripts/setup installs it)"; exit 1; }
done
config="$src/deploy/config/cell-sim.yaml"
profiles="$src/deploy/dds/profiles.xml"
[[ -r "$config" && -r "$profiles" ]] || { echo "FAILED: $config or $profiles missing"; exit 1; }

work="$(mktemp -d /tmp/cell-tshark.XXXXXX)"
capture="$work/cell.pcapng"
declare -A pid=()   # name -> pid of every process started here

stop_one() {  # SIGTERM, up to 5 s, then SIGKILL
  local p=$1
  kill -TERM "$p" 2>/dev/null || { wait "$p" 2>/dev/null || true; return 0; }
  for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$p" 2>/dev/null || true
  wait "$p" 2>/dev/null || true
}
stop_all() {  # the services first, the capture last: it sees them go
  local name
  for name in "${!pid[@]}"; do
    [[ $name == dumpcap ]] && continue
    stop_one "${pid[$name]}"
    unset "pid[$name]"
  done
  if [[ -n "${pid[dumpcap]:-}" ]]; then
    stop_one "${pid[dumpcap]}"
    unset "pid[dumpcap]"
  fi
}
cleanup() {
  stop_all
  rm -rf "$work"
  fastdds shm clean >/dev/null 2>&1 || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- the capture, before the first participant, so that it sees the whole discovery -------
# -B: a larger kernel buffer than the default 2 MiB (the cell sends about 5000 datagrams/s)
dumpcap -i lo -f "$capture_filter" -B 16 -q -w "$capture" >"$work/dumpcap.log" 2>&1 &
pid[dumpcap]=$!
# capturing once the file has its header: dumpcap says "Capturing on" before it opens the
# interface, and writes the file only once it has
for _ in $(seq 100); do
  [[ -s "$capture" ]] && break
  kill -0 "${pid[dumpcap]}" 2>/dev/null || break
  sleep 0.1
done
if [[ ! -s "$capture" ]]; then
  msg=$(grep -v '^$' "$work/dumpcap.log" | head -3)
  grep -qi "permission" <<<"$msg" && skip "this user may not capture on lo: $msg"
  fail "dumpcap did not start capturing on lo with filter '$capture_filter': $msg"
fi
note "capturing on lo: $capture_filter (domain $domain)"

# --- the cell -----------------------------------------------------------------------------
start() {  # start NAME: a service in the background, plain (no DDS-Security) one-host profile
  local name=$1
  env -u CELL_SECURITY_DIR -u CELL_IDENTITY -u FASTDDS_DEFAULT_PROFILES_FILE \
    "$bin/$name" --config "$config" --domain "$domain" --profiles "$profiles" >"$work/$name.log" 2>&1 &
  pid[$name]=$!
}
for s in cell-sim cell-sensor cell-motion cell-force; do start "$s"; done
# ready: cell-sensor has tared (200 readings from cell-sim arrived, it publishes the wrench)
# and cell-force is up (it reads the wrench and the robot state)
ready() { grep -qs "tared: bias" "$work/cell-sensor.log" && grep -qs "\] ready;" "$work/cell-force.log"; }
for _ in $(seq $((ready_s * 10))); do
  ready && break
  for s in cell-sim cell-sensor cell-motion cell-force; do
    kill -0 "${pid[$s]}" 2>/dev/null || fail "$s ended before the cell was ready"
  done
  sleep 0.1
done
ready || fail "the cell was not ready within $ready_s s (cell-sensor tared, cell-force ready)"
note "cell ready (cell-sim, cell-sensor, cell-motion, cell-force); capturing $capture_s s more"
sleep "$capture_s"
for s in cell-sim cell-sensor cell-motion cell-force dumpcap; do
  kill -0 "${pid[$s]}" 2>/dev/null || fail "$s ended during the capture"
done
stop_all
note "every process stopped; capture $(stat -c %s "$capture") bytes, dumpcap: $(grep -m1 "received/dropped" "$work/dumpcap.log" || true)"

# --- what the dissector reads ---------------------------------------------------------------
# One pass of tshark over the capture (the machine may be busy: each pass dissects every
# packet), one line per RTPS packet, every occurrence of each field, in the order of the
# submessages: source GUID prefix (RTPS header), submessage ids, writerIds, topic names,
# endpoint GUIDs, serialized data (hex, after the 4-byte encapsulation header).
fields=(rtps.guidPrefix.src rtps.sm.id rtps.sm.wrEntityId rtps.param.topicName rtps.param.endpoint_guid rtps.issueData)
args=()
for f in "${fields[@]}"; do args+=(-e "$f"); done
if ! tshark -n -r "$capture" -Y rtps -T fields -E occurrence=a -E aggregator=, -E separator=/t "${args[@]}" \
    >"$work/rtps.tsv" 2>"$work/tshark.err"; then
  grep -v '^Running as user' "$work/tshark.err" || true
  fail "tshark could not read the capture $capture"
fi
packets=$(wc -l <"$work/rtps.tsv")
# AWK_PROGRAM: awk over the packets, with has(LIST, X) (X one of LIST's comma-separated
# items) and sedp (the packet holds a DATA of the SEDP publications writer 0x000003c2,
# DATA(w), or subscriptions writer 0x000004c2, DATA(r): endpoint discovery)
packets_awk() {
  awk -F'\t' -v wrench="$wrench_topic" "$@" '
    function has(list, x,   n, a, i) { n = split(list, a, ","); for (i = 1; i <= n; i++) if (a[i] == x) return 1; return 0 }
    { prefix = $1; ids = $2; writers = $3; topics = $4; guids = $5; data = $6
      sedp = has(ids, "0x15") && (has(writers, "0x000003c2") || has(writers, "0x000004c2")) }
    '"$AWK_PROGRAM" "$work/rtps.tsv"
}
# 1. the topics of the endpoint discovery (PID_TOPIC_NAME of each DATA(w) and DATA(r))
topics=$(AWK_PROGRAM='sedp { n = split(topics, t, ","); for (i = 1; i <= n; i++) if (t[i] != "") print t[i] }' packets_awk | sort -u)
missing=()
for t in "${expected_topics[@]}"; do
  grep -qxF "$t" <<<"$topics" || missing+=("$t")
done
# 2. the writers of the wrench topic: each DATA(w)/DATA(r) has one topic name and one endpoint
#    GUID (PID_ENDPOINT_GUID), so the i-th of each in a packet belong together; a writer's GUID
#    ends in entity kind 0x02 or 0x03 (a reader's 0x04 or 0x07)
writers=$(AWK_PROGRAM='sedp { n = split(topics, t, ","); m = split(guids, g, ",")
    if (n == m) for (i = 1; i <= n; i++) if (t[i] == wrench && g[i] ~ /0[23]$/) print g[i] }' packets_awk | sort -u)
# ... and the DATA submessages of each: packets from that writer's participant (the GUID
#     prefix of the RTPS header) with DATA whose writerId is its entity id; a best-effort writer
#     sends no HEARTBEAT or GAP, so each occurrence of the entity id is one DATA. The payload
#     lengths from the packets that hold that writer's submessage alone.
data_total=0
lengths=""
for g in $writers; do
  prefix=${g:0:24} entity=0x${g:24:8}
  read -r n lens < <(AWK_PROGRAM='prefix == p && has(ids, "0x15") {
      k = split(writers, w, ","); for (i = 1; i <= k; i++) if (w[i] == e) c++
      if (k == 1 && w[1] == e) len[length(data) / 2] = 1 }
    END { l = ""; for (x in len) l = l x ","; print c + 0, l }' packets_awk -v p="$prefix" -v e="$entity")
  data_total=$((data_total + n))
  lengths+="${lens//,/$'\n'}"$'\n'
  note "wrench writer $prefix|$entity: $n DATA submessages"
done
lengths=$(sed '/^$/d' <<<"$lengths" | sort -un)
# what Wireshark's GUI shows: the dissector names the topic of a user DATA from the DATA(w) it
# saw ("Topic Information (from Discovery)", the same field rtps.param.topicName)
named=$(AWK_PROGRAM='!sedp && has(ids, "0x15") && has(topics, wrench) { c++ } END { print c + 0 }' packets_awk)

echo "RTPS packets captured: $packets"
echo "topics in DATA(w)/DATA(r): $(tr '\n' ' ' <<<"$topics")"
echo "wrench writers (GUID): $(tr '\n' ' ' <<<"$writers")"
echo "DATA submessages from the wrench writers: $data_total"
echo "packets with a DATA the dissector names $wrench_topic: $named"
echo "serialized data lengths of the wrench samples (after the 4-byte encapsulation header): $(tr '\n' ' ' <<<"$lengths")"

problems=()
((${#missing[@]} == 0)) || problems+=("topics not in the discovery data: ${missing[*]}")
[[ -n "$writers" ]] || problems+=("no DATA(w) announces a writer of $wrench_topic")
((data_total >= min_data)) || problems+=("$data_total DATA submessages from the wrench writer, expected at least $min_data")
if [[ -n "$lengths" ]]; then
  [[ $(wc -l <<<"$lengths") -eq 1 && $lengths -gt 0 ]] ||
    problems+=("the wrench samples' lengths are not one constant > 0: $(tr '\n' ' ' <<<"$lengths")")
elif ((data_total > 0)); then
  problems+=("no serialized data read from the wrench DATA submessages")
fi
if ((${#problems[@]})); then
  dump_logs
  printf 'FAILED: %s\n' "${problems[@]}"
  exit 1
fi
echo "PASSED: tshark reads the cell's RTPS: ${#expected_topics[@]} topics in discovery, $data_total wrench DATA submessages of $lengths bytes ($((SECONDS - t0)) s)"
