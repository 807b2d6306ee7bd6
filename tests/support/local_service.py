"""What the Python tests that run a real server and worker on loopback share: polling,
starting a process in its own session with its output in a log file, stopping only
what it started, and the log tails printed when a test fails.
Imported by tests/blender/submit_test.py and tests/integration/openapi/client_job.py
(each puts tests/support on sys.path)."""

import contextlib
import os
import signal
import subprocess
import sys
import time


def wait_for(what, predicate, seconds, step=0.2, error=AssertionError):
    """predicate()'s first truthy value, polled every `step`; raises `error` naming what
    it waited for after `seconds`."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise error(f"timed out after {seconds} s waiting for {what}")


def start(args, log_path):
    """The process in a session of its own, stdout and stderr into log_path."""
    return subprocess.Popen(args, stdout=open(log_path, "wb"), stderr=subprocess.STDOUT, start_new_session=True)


def stop(process):
    """SIGTERM to the process's session (only what it started), SIGKILL after 20 s."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def print_log_tails(work, names=("server.log", "worker.log"), chars=4000):
    for name in names:
        path = os.path.join(work, name)
        if os.path.exists(path):
            print(f"---- {name} (tail) ----", file=sys.stderr)
            print(open(path, errors="replace").read()[-chars:], file=sys.stderr)


@contextlib.contextmanager
def running_service(server_bin, photonfarm_bin, work, client_token, worker_token, worker_name,
                    worker_args=(), error=AssertionError):
    """photonfarm-server on a free loopback port with its data in `work`, and one worker
    registered with it; yields (url, the worker's process). On the way out both are
    stopped, and when the body failed their log tails are printed first."""
    os.makedirs(work, exist_ok=True)
    port_file = os.path.join(work, "port")
    server = start([server_bin, "--data", os.path.join(work, "data"), "--port", "0", "--port-file", port_file,
                    "--client-token", client_token, "--worker-token", worker_token, "--lease-seconds", "30"],
                   os.path.join(work, "server.log"))
    worker = None
    try:
        wait_for("the server's port", lambda: os.path.exists(port_file) and open(port_file).read().strip(), 30,
                 error=error)
        url = "http://127.0.0.1:" + open(port_file).read().strip()
        worker = start([photonfarm_bin, "worker", "--server", url, "--token", worker_token, "--name", worker_name,
                        "--cache-dir", os.path.join(work, "cache"), "--poll-seconds", "1", *worker_args],
                       os.path.join(work, "worker.log"))
        yield url, worker
    except BaseException:
        print_log_tails(work)
        raise
    finally:
        if worker:
            stop(worker)
        stop(server)
