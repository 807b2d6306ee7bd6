#!/usr/bin/env python3
"""Lost hosts, on one machine: the photonfarm server and three workers as separate hosts.

Each runs in its own network namespace, joined by veth pairs to a bridge in the root
namespace (where this script talks to the server). Real processes: photonfarm-server on
a temporary data directory with 3 s leases, and three `photonfarm worker` processes on
llvmpipe, each with its own cache directory, checkpointing after every pass. A batch
of tiny frames is submitted, then, mid-job:

  * one worker's link is cut (its veth set down: packets vanish, the process lives)
    and restored once its job has been leased to another worker;
  * another worker is killed with SIGKILL.

The batch must complete, and the script reports and checks:
  jobs lost              submitted frames without exactly one accepted result (0)
  frames rendered twice  frames with two accepted results or two leases alive at
                         once, read from the server's SQLite file (0)
  time to recover        from the cut / kill to the affected job being leased again,
                         and to it finishing
plus: the resumed leases started from the checkpoint (start_pass > 0); the cut-off
worker's late calls after the link came back were refused (409/410) and it then
finished new leases; every log line is a JSON object with time, level, component and
message; no token appears in any log.

Needs root and `ip netns` (iproute2), and a kernel and sandbox that let this process make
network namespaces, veth pairs and a bridge (a chroot or an unprivileged container may
not: `ip netns add` fails there). A probe tries each of those first; without any of them
the script exits 77 (skipped) and prints why. Once the probe passed, every failure is a
failure. Every wait is on
a condition with a deadline; namespaces, links and processes are removed on any exit
(and leftovers of a run that was killed are removed by the next one).

Environment: PHOTONFARM_SERVER, PHOTONFARM_BIN (the built binaries), PHOTONFARM_SCENE
(a .glb), PHOTONFARM_ARTIFACTS (optional: where the logs and a summary go),
FARM_FRAMES (40).
"""
import datetime
import ipaddress
import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

SKIP = 77
CLIENT_TOKEN = "farm-client-" + os.urandom(6).hex()
WORKER_TOKEN = "farm-worker-" + os.urandom(6).hex()
LEASE_SECONDS = 3
PORT = 8080
FRAMES = int(os.environ.get("FARM_FRAMES", "40"))
SETTINGS = {"width": 16, "height": 12, "passes": 32, "photons": 500}
# A worker is cut or killed only while at least this many passes of its job remain
# (a pass takes milliseconds here: the margin keeps the job from finishing first).
PASSES_TO_GO = 16
PREFIX = "pff"  # every namespace and link of a run: pff<pid>...
DEADLINE = time.monotonic() + 240  # the whole run, well inside CTest's timeout
RFC3339 = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$")


def say(*args):
    print("farm:", *args, flush=True)


class Failed(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failed(message)


def run(*cmd, ok=False):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0 and not ok:
        raise Failed(f"{' '.join(cmd)}: {r.stderr.strip() or r.returncode}")
    return r


def wait_for(what, condition, timeout, interval=0.05):
    """condition() until truthy, at most timeout seconds (and never past DEADLINE)."""
    end = min(time.monotonic() + timeout, DEADLINE)
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() >= end:
            raise Failed(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


# ---------------------------------------------------------------- the network

def remove_leftovers():
    """Namespaces, links and work folders of earlier runs whose process is gone (killed
    by a timeout)."""
    tmp = tempfile.gettempdir()
    for name in os.listdir(tmp):
        m = re.match(r"^photonfarm-farm-(\d+)-", name)
        if m and not os.path.exists(f"/proc/{m.group(1)}"):
            shutil.rmtree(os.path.join(tmp, name), ignore_errors=True)
    names = run("ip", "netns", "list", ok=True).stdout.split()
    links = re.findall(r"^\d+: ([^:@]+)", run("ip", "-o", "link", "show", ok=True).stdout, re.M)
    for name in set(names) | set(links):
        m = re.match(rf"^{PREFIX}(\d+)", name)
        if not m or os.path.exists(f"/proc/{m.group(1)}"):
            continue
        if name in names:
            for pid in run("ip", "netns", "pids", name, ok=True).stdout.split():
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except (ProcessLookupError, ValueError):
                    pass
            run("ip", "netns", "del", name, ok=True)
        else:
            run("ip", "link", "del", name, ok=True)


def free_subnet():
    """A 10.x.y.0/24 that no route of this machine overlaps."""
    used = []
    for line in run("ip", "-4", "route", "show", "table", "all", ok=True).stdout.splitlines():
        word = line.split()[0] if line.split() else ""
        if word in ("local", "broadcast", "unreachable", "blackhole", "prohibit"):
            word = line.split()[1]
        try:
            used.append(ipaddress.ip_network(word if word != "default" else "0.0.0.0/32", strict=False))
        except ValueError:
            pass
    for n in range(os.getpid() % 200, os.getpid() % 200 + 200):
        net = ipaddress.ip_network(f"10.{200 + n % 50}.{n // 50 % 250}.0/24")
        if not any(net.overlaps(u) for u in used if u.prefixlen > 0):
            return net
    raise Failed("no free 10.x.y.0/24 subnet")


class Network:
    """A bridge in the root namespace with one namespace per host on a veth pair."""

    def __init__(self):
        self.tag = f"{PREFIX}{os.getpid()}"
        self.bridge = self.tag + "b"
        self.hosts = {}  # name -> (namespace, root-side link, address)
        self.subnet = free_subnet()
        self.addresses = list(self.subnet.hosts())
        run("ip", "link", "add", self.bridge, "type", "bridge")
        run("ip", "addr", "add", f"{self.addresses[-1]}/24", "dev", self.bridge)
        run("ip", "link", "set", self.bridge, "up")

    def add_host(self, name, index):
        ns, link, address = f"{self.tag}{name}", f"{self.tag}v{index}", self.addresses[index]
        self.hosts[name] = (ns, link, address)
        run("ip", "netns", "add", ns)
        run("ip", "link", "add", link, "type", "veth", "peer", "name", "eth0", "netns", ns)
        run("ip", "link", "set", link, "master", self.bridge, "up")
        run("ip", "-n", ns, "addr", "add", f"{address}/24", "dev", "eth0")
        run("ip", "-n", ns, "link", "set", "eth0", "up")
        run("ip", "-n", ns, "link", "set", "lo", "up")
        return ns, str(address)

    def cut(self, name):
        run("ip", "link", "set", self.hosts[name][1], "down")

    def restore(self, name):
        run("ip", "link", "set", self.hosts[name][1], "up")

    def remove(self):
        for ns, link, _ in self.hosts.values():
            run("ip", "link", "del", link, ok=True)
            run("ip", "netns", "del", ns, ok=True)
        run("ip", "link", "del", self.bridge, ok=True)


def network_namespaces_unavailable():
    """Why this process cannot build the test's network, or None when it can: a probe of
    each kind of object the test makes (a namespace, a veth pair into it, a bridge, a
    process inside it), removed again."""
    ns, link, bridge = f"{PREFIX}{os.getpid()}probe", f"{PREFIX}{os.getpid()}pv", f"{PREFIX}{os.getpid()}pb"
    steps = [("ip", "netns", "add", ns),
             ("ip", "link", "add", link, "type", "veth", "peer", "name", "eth0", "netns", ns),
             ("ip", "link", "add", bridge, "type", "bridge"),
             ("ip", "netns", "exec", ns, "ip", "link", "set", "lo", "up")]
    try:
        for cmd in steps:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
            if r.returncode != 0:
                return f"`{' '.join(cmd[:4])}` failed: {r.stderr.strip() or r.returncode}"
        return None
    finally:
        for cmd in (("ip", "link", "del", bridge), ("ip", "link", "del", link), ("ip", "netns", "del", ns)):
            subprocess.run(cmd, capture_output=True, timeout=30)


# ---------------------------------------------------------------- processes

class Processes:
    def __init__(self):
        self.procs = {}

    def start(self, name, ns, argv, log, env):
        out = open(log, "wb")
        self.procs[name] = subprocess.Popen(["ip", "netns", "exec", ns] + argv, stdout=out, stderr=subprocess.STDOUT,
                                            env=env, start_new_session=True)
        out.close()
        return self.procs[name]

    def kill(self, name):
        p = self.procs[name]
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)  # `ip netns exec` execs the command: this is the process itself
        p.wait(timeout=10)

    def stop_all(self):
        for name, p in self.procs.items():
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
        for p in self.procs.values():
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass


# ---------------------------------------------------------------- the API and the store

class Api:
    def __init__(self, url):
        self.url = url

    def call(self, method, path, body=None, content_type="application/json", headers=None, timeout=10):
        data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
        req = urllib.request.Request(self.url + path, data=data, method=method)
        req.add_header("Authorization", "Bearer " + CLIENT_TOKEN)
        if data is not None:
            req.add_header("Content-Type", content_type)
        for k, v in (headers or {}).items():
            req.add_header(k, v)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()
        except (urllib.error.URLError, OSError):
            return 0, b""

    def json(self, method, path, body=None, **kw):
        status, raw = self.call(method, path, body, **kw)
        return status, (json.loads(raw) if raw[:1] in (b"{", b"[") else None)


def submit_frames(api, scene, count, settings):
    """The batch: one POST /api/v1/batches, one job per frame (frame i renders the
    scene's camera 0; frames differ by job, which is all the test needs). Returns the
    jobs' ids in frame order; everything after this reads jobs, not the batch."""
    body = {"scene": scene, "name": "farm", "settings": settings, "frames": {"cameras": [0] * count}}
    status, batch = api.json("POST", "/api/v1/batches", body, headers={"Idempotency-Key": "farm-batch"})
    check(status == 201 and batch, f"submit batch: HTTP {status} {batch}")
    check(len(batch.get("jobs", [])) == count, f"batch has {len(batch.get('jobs', []))} jobs, want {count}")
    return batch["jobs"]


class Store:
    """Read-only queries on the server's SQLite file (WAL: readers see committed rows)."""

    def __init__(self, path):
        self.path = path

    def rows(self, sql, *args):
        db = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True, timeout=5)
        try:
            return db.execute(sql, args).fetchall()
        finally:
            db.close()


def log_lines(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8", "strict").splitlines()


def json_log(path):
    """Every line of a log as JSON objects; Failed on the first that is not one."""
    out = []
    for n, line in enumerate(log_lines(path), 1):
        try:
            obj = json.loads(line)
        except ValueError:
            raise Failed(f"{path}:{n}: not a JSON line: {line[:200]!r}")
        check(isinstance(obj, dict) and all(k in obj for k in ("time", "level", "component", "message")),
              f"{path}:{n}: lacks time/level/component/message: {line[:200]}")
        check(RFC3339.match(obj["time"]), f"{path}:{n}: time {obj['time']!r} is not RFC 3339 UTC")
        out.append(obj)
    return out


def epoch(rfc3339):
    return datetime.datetime.strptime(rfc3339, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=datetime.timezone.utc).timestamp()


# ---------------------------------------------------------------- the test

def farm_test(work, server_bin, worker_bin, scene_path):
    net = Network()
    procs = Processes()
    try:
        return scenario(work, net, procs, server_bin, worker_bin, scene_path)
    finally:
        procs.stop_all()
        net.remove()


def scenario(work, net, procs, server_bin, worker_bin, scene_path):
    started = time.monotonic()
    env = dict(os.environ, PHOTONFARM_CLIENT_TOKEN=CLIENT_TOKEN, PHOTONFARM_WORKER_TOKEN=WORKER_TOKEN)
    env.pop("PHOTONFARM_LOG_FORMAT", None)
    server_ns, server_ip = net.add_host("s", 1)
    procs.start("server", server_ns, [server_bin, "--data", f"{work}/data", "--host", server_ip, "--port", str(PORT),
                                      "--lease-seconds", str(LEASE_SECONDS), "--sweep-interval-ms", "100",
                                      "--preview-interval-ms", "100", "--log-format", "json"],
                f"{work}/server.log", env)
    api = Api(f"http://{server_ip}:{PORT}")
    wait_for("the server's /healthz across the bridge (if the server runs, is bridged traffic filtered? "
             "sysctl net.bridge.bridge-nf-call-iptables)", lambda: api.call("GET", "/healthz")[0] == 200, 20)
    store = Store(f"{work}/data/photonfarm.db")

    # Three hosts: w1 has its link cut, w2 is killed, w3 is left alone. w3 takes its log
    # format from the environment, the others from the flag.
    workers = {}
    for i, name in enumerate(("w1", "w2", "w3")):
        ns, _ = net.add_host(name, 11 + i)
        argv = [worker_bin, "worker", "--server", api.url, "--name", f"farm-{name}", "--cache-dir", f"{work}/{name}",
                "--checkpoint-every", "0", "--poll-seconds", "2", "--preview-every", "1"]
        wenv = dict(env)
        if name == "w3":
            wenv["PHOTONFARM_LOG_FORMAT"] = "json"
        else:
            argv += ["--log-format", "json"]
        procs.start(name, ns, argv, f"{work}/{name}.log", wenv)
        workers[name] = f"farm-{name}"

    with open(scene_path, "rb") as f:
        status, scene = api.json("POST", "/api/v1/scenes", f.read(), content_type="model/gltf-binary")
    check(status in (200, 201), f"scene upload: HTTP {status}")
    ids = dict(wait_for("three workers registered", lambda: (lambda r: r if len(r) == 3 else None)(
        store.rows("SELECT name, id FROM workers")), 90))
    wid = {name: ids[workers[name]] for name in workers}
    jobs = submit_frames(api, scene["id"], FRAMES, SETTINGS)
    t_submit = time.time()
    say(f"{FRAMES} frames of {SETTINGS['width']}x{SETTINGS['height']}, {SETTINGS['passes']} passes, "
        f"submitted to 3 workers on {net.subnet}")

    def leased_mid_job(worker, other_than=""):
        """An active lease of the worker on a job with a checkpoint and passes to go."""
        r = store.rows("SELECT l.id, l.job_id, j.checkpoint_passes FROM leases l JOIN jobs j ON j.id = l.job_id "
                       "WHERE l.state = 'active' AND l.worker_id = ? AND j.checkpoint_passes >= 1 "
                       "AND j.checkpoint_passes <= j.passes_total - ? AND j.id != ?", worker, PASSES_TO_GO, other_than)
        return r[0] if r else None

    def lease_state(lease):
        return store.rows("SELECT state FROM leases WHERE id = ?", lease)[0][0]

    # The cut: w1's link goes down mid-job; the process keeps running. Should the job
    # still finish before the cut takes hold (a lost race, never seen), the link comes
    # back and the next job is cut instead.
    for attempt in range(3):
        cut_lease, cut_job, cut_at_pass = wait_for("w1 mid-job with a checkpoint", lambda: leased_mid_job(wid["w1"]),
                                                   60, 0.01)
        net.cut("w1")
        t_cut = time.time()
        ended = wait_for("w1's cut-off lease to end", lambda: lease_state(cut_lease) != "active" and lease_state(cut_lease),
                         LEASE_SECONDS + 30)
        if ended == "expired":
            break
        say(f"w1 finished {cut_job} before its link went down ({ended}); cutting the next job")
        net.restore("w1")
    check(ended == "expired", f"w1's cut-off lease ended {ended}, not expired, {attempt + 1} times")
    say(f"cut w1's link at checkpoint pass {cut_at_pass} of {cut_job}; its lease expired")

    def next_lease(job, after):
        r = store.rows("SELECT id, worker_id, start_pass, created_ms FROM leases WHERE job_id = ? AND id != ? "
                       "AND created_ms >= (SELECT created_ms FROM leases WHERE id = ?) ORDER BY created_ms LIMIT 1",
                       job, after, after)
        return r[0] if r else None

    # The link comes back once the job has moved on to another worker.
    cut_next = wait_for("the cut-off job leased again", lambda: next_lease(cut_job, cut_lease), 60)
    net.restore("w1")
    t_restore = time.time()
    say(f"restored w1's link {t_restore - t_cut:.1f} s after the cut")

    # The kill: w2 mid-job.
    kill_lease, kill_job, kill_at_pass = wait_for("w2 mid-job with a checkpoint",
                                                  lambda: leased_mid_job(wid["w2"], cut_job), 60, 0.01)
    procs.kill("w2")
    t_kill = time.time()
    say(f"killed w2 (SIGKILL) at checkpoint pass {kill_at_pass} of {kill_job}")
    ended = wait_for("the killed worker's lease to end", lambda: lease_state(kill_lease) != "active" and lease_state(kill_lease),
                     LEASE_SECONDS + 30)
    check(ended == "expired", f"the killed worker's lease ended {ended}, not expired: it finished before the kill")
    kill_next = wait_for("the killed worker's job leased again", lambda: next_lease(kill_job, kill_lease), 60)

    # w1's late calls on its old lease are refused, and it goes on to serve new leases.
    def refused_late_call():
        for e in json_log(f"{work}/w1.log"):
            if e.get("lease") == cut_lease and e.get("status") in (409, 410) and epoch(e["time"]) >= t_restore - 0.5:
                return e
        return None
    refusal = wait_for("w1's late call on its old lease refused (409/410)", refused_late_call, 60)

    def finished():
        states = store.rows("SELECT state, COUNT(*) FROM jobs GROUP BY state")
        counts = dict(states)
        check(counts.get("failed", 0) == 0 and counts.get("cancelled", 0) == 0, f"jobs failed: {counts}")
        return counts.get("done", 0) == FRAMES
    wait_for(f"all {FRAMES} frames done", finished, 150, 0.2)
    t_done = time.time()

    # ---- the figures, from the store and the API
    lost = 0
    for job in jobs:
        status, j = api.json("GET", f"/api/v1/jobs/{job}")
        png_status, _ = api.call("GET", f"/api/v1/jobs/{job}/result.png")
        if not (status == 200 and j["state"] == "done" and j["passes"] == SETTINGS["passes"] and png_status == 200):
            lost += 1
    twice, overlaps = 0, []
    for job in jobs:
        leases = store.rows("SELECT id, state, created_ms, expires_ms FROM leases WHERE job_id = ? ORDER BY created_ms",
                            job)
        done_events = store.rows("SELECT COUNT(*) FROM events WHERE job_id = ? AND type = 'state' "
                                 "AND json_extract(data, '$.state') = 'done'", job)[0][0]
        accepted = sum(1 for l in leases if l[1] == "done")
        if accepted != 1 or done_events != 1:
            twice += 1
        # Never two leases alive at once: each earlier lease ended (expired or failed,
        # not done) before the next began, and only the last one was accepted.
        for a, b in zip(leases, leases[1:]):
            if a[1] not in ("expired", "failed") or (a[1] == "expired" and a[3] > b[2]):
                overlaps.append((job, a, b))
    refused_at_server = [e for e in json_log(f"{work}/server.log")
                         if e.get("component") == "http" and e.get("lease") == cut_lease and e.get("status") in (409, 410)]
    w1_after = store.rows("SELECT COUNT(*) FROM leases WHERE worker_id = ? AND state = 'done' AND created_ms > ?",
                          wid["w1"], int(t_restore * 1000))[0][0]
    finish_ms = {job: store.rows("SELECT finished_ms FROM jobs WHERE id = ?", job)[0][0] for job in (cut_job, kill_job)}
    recover = {
        "cut": {"job": cut_job, "leasedAgainSeconds": round(cut_next[3] / 1000 - t_cut, 2),
                "finishedSeconds": round(finish_ms[cut_job] / 1000 - t_cut, 2), "startPass": cut_next[2]},
        "kill": {"job": kill_job, "leasedAgainSeconds": round(kill_next[3] / 1000 - t_kill, 2),
                 "finishedSeconds": round(finish_ms[kill_job] / 1000 - t_kill, 2), "startPass": kill_next[2]},
    }
    name_of = {v: k for k, v in wid.items()}
    resumed_logs = [e for name in ("w1", "w2", "w3") for e in json_log(f"{work}/{name}.log")
                    if e.get("lease") in (cut_next[0], kill_next[0]) and "resuming from pass" in e["message"]]
    logs = [f"{work}/{n}.log" for n in ("server", "w1", "w2", "w3")]
    line_count = sum(len(json_log(p)) for p in logs)  # Failed on any line that is not JSON
    leaked = [p for p in logs if CLIENT_TOKEN in open(p, errors="replace").read()
              or WORKER_TOKEN in open(p, errors="replace").read()]
    status, metrics = api.call("GET", "/metrics")
    stale = re.search(rb'^photonfarm_workers\{state="stale"\} (\d+)$', metrics, re.M)

    summary = {
        "frames": FRAMES, "workers": 3, "settings": SETTINGS, "leaseSeconds": LEASE_SECONDS,
        "jobsLost": lost, "framesRenderedTwice": twice, "overlappingLeases": len(overlaps),
        "recovery": recover, "lateCallRefused": {"status": refusal.get("status"), "lease": cut_lease,
                                                 "serverLines": len(refused_at_server)},
        "cutWorkerLeasesAfterRestore": w1_after, "batchSeconds": round(t_done - t_submit, 1),
        "runSeconds": round(time.monotonic() - started, 1), "jsonLogLines": line_count,
    }
    say(f"jobs lost: {lost}")
    say(f"frames rendered twice: {twice} (overlapping leases: {len(overlaps)})")
    for what, r in (("cut link", recover["cut"]), ("kill -9", recover["kill"])):
        say(f"time to recover ({what}): leased again after {r['leasedAgainSeconds']:.1f} s, "
            f"finished after {r['finishedSeconds']:.1f} s, resumed from pass {r['startPass']}")
    say(f"w1's late call on {cut_lease} refused with HTTP {refusal.get('status')} "
        f"({len(refused_at_server)} refusal(s) in the server's log); w1 then finished {w1_after} new lease(s)")
    say(f"batch of {FRAMES} frames done in {t_done - t_submit:.1f} s; {line_count} log lines, all JSON")

    check(lost == 0, f"{lost} job(s) lost")
    check(twice == 0, f"{twice} frame(s) rendered twice")
    check(not overlaps, f"leases alive at once: {overlaps[:3]}")
    for what, r in recover.items():
        check(r["startPass"] > 0, f"{what}: the job restarted from pass 0, not from its checkpoint")
        check(r["leasedAgainSeconds"] < LEASE_SECONDS + 30, f"{what}: re-leased only after {r['leasedAgainSeconds']} s")
    check(name_of.get(cut_next[1]) != "w1", "the cut-off job was leased again to the cut-off worker itself")
    check(len(resumed_logs) == 2, f"the resuming workers did not log 'resuming from pass' for both leases: {resumed_logs}")
    check(refused_at_server, "the server's log shows no refusal of the cut-off worker's old lease")
    check(w1_after >= 1, "w1 served no new lease after its link came back")
    check(not leaked, f"a token appears in {leaked}")
    check(status == 200 and stale and int(stale.group(1)) >= 1, "/metrics does not count the killed worker as stale")
    return summary


def main():
    if os.geteuid() != 0:
        say("skipped: needs root (network namespaces)")
        return SKIP
    if not shutil.which("ip") or subprocess.run(["ip", "netns", "list"], capture_output=True).returncode != 0:
        say("skipped: needs iproute2 with `ip netns` (scripts/install-deps)")
        return SKIP
    why = network_namespaces_unavailable()
    if why:
        say(f"skipped: cannot make network namespaces here (a chroot or unprivileged container?): {why}")
        return SKIP
    server_bin = os.environ.get("PHOTONFARM_SERVER", "build/server/photonfarm-server")
    worker_bin = os.environ.get("PHOTONFARM_BIN", "build/worker/photonfarm")
    scene = os.environ.get("PHOTONFARM_SCENE", "scenes/cornell_box.glb")
    artifacts = os.environ.get("PHOTONFARM_ARTIFACTS")
    remove_leftovers()
    work = tempfile.mkdtemp(prefix=f"photonfarm-farm-{os.getpid()}-")
    # A SIGTERM / SIGINT (CTest's or a user's) unwinds through the cleanup too.
    def on_signal(sig, _frame):
        raise Failed(f"stopped by signal {sig}")
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, on_signal)
    started = time.monotonic()
    code, summary = 1, {}
    try:
        summary = farm_test(work, server_bin, worker_bin, scene)
        say(f"passed in {time.monotonic() - started:.1f} s")
        code = 0
    except Failed as e:
        summary = {"failure": str(e)}
        say(f"FAILED: {e}")
        for name in ("server", "w1", "w2", "w3"):
            path = f"{work}/{name}.log"
            if os.path.exists(path):
                tail = log_lines(path)[-15:]
                say(f"--- last lines of {name}.log")
                print("\n".join(tail), flush=True)
    finally:
        if artifacts:
            os.makedirs(artifacts, exist_ok=True)
            for name in ("server", "w1", "w2", "w3"):
                if os.path.exists(f"{work}/{name}.log"):
                    shutil.copy(f"{work}/{name}.log", f"{artifacts}/{name}.log")
            with open(f"{artifacts}/summary.json", "w") as f:
                json.dump(dict(summary, runSeconds=round(time.monotonic() - started, 1)), f, indent=2)
        shutil.rmtree(work, ignore_errors=True)
    return code


if __name__ == "__main__":
    sys.exit(main())
