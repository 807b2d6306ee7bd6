"""OpenApi.ClientFromSpecDrivesAJob: a client made from api/openapi.yaml alone
(spec_client.py) drives one whole job against the real photonfarm-server with a real
`photonfarm worker` on loopback: upload a scene, submit a tiny job (and replay it by its
Idempotency-Key), wait until the worker has rendered it, follow its events, fetch the
tiles and both results, list it, delete it.

usage: client_job.py SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR WORK_DIR
"""

import os
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [here, os.path.join(here, "..", "..", "support")]
import local_service  # noqa: E402
from spec_client import SpecClient, SpecError  # noqa: E402

CLIENT, WORKER = "spec-client", "spec-worker"
SETTINGS = {"width": 32, "height": 24, "passes": 3, "photons": 2000, "seed": 7}
TIMEOUT = 240  # seconds for the render on llvmpipe, with a shared machine's margin


def expect(condition, message):
    if not condition:
        raise SpecError(message)


def wait_for(what, predicate, seconds=TIMEOUT, step=0.2):
    return local_service.wait_for(what, predicate, seconds, step, SpecError)


def drive(api, scene_bytes):
    # ---- The server is up and the worker registered ----
    expect(api.call("healthz").status == 200, "healthz")
    wait_for("readyz", lambda: api.call("readyz").status == 200)
    workers = wait_for("the worker to register", lambda: api.call("listWorkers").json()["workers"])
    print(f"worker {workers[0]['id']} on {workers[0].get('glRenderer')!r}")

    # ---- Upload the scene ----
    uploaded = api.call("uploadScene", body=scene_bytes, content_type="model/gltf-binary")
    expect(uploaded.status in (200, 201), f"uploadScene answered {uploaded.status}")
    scene = uploaded.json()
    expect(api.call("getScene", id=scene["id"]).json()["id"] == scene["id"], "getScene names another scene")
    expect(api.call("getRenderSettingsSchema").json().get("title") == "RenderSettings", "the settings schema")

    # ---- Submit, and replay by the Idempotency-Key ----
    request = {"scene": scene["id"], "settings": SETTINGS, "name": "spec client", "labels": {"suite": "openapi"}}
    created = api.call("createJob", body=request, **{"Idempotency-Key": "spec-client-job"})
    expect(created.status == 201, f"createJob answered {created.status}: {created.body[:300]!r}")
    job = created.json()
    expect(job["state"] == "queued" and job["passesTotal"] == SETTINGS["passes"], f"a new job: {job}")
    replay = api.call("createJob", body=request, **{"Idempotency-Key": "spec-client-job"})
    expect(replay.status == 200 and replay.json()["id"] == job["id"], "the replay answers the same job with 200")

    # ---- Poll until the worker has finished it; the states only go forwards ----
    order = ["queued", "leased", "running", "done"]
    seen = []

    def finished():
        state = api.call("getJob", id=job["id"]).json()["state"]
        expect(state in order, f"the job became {state}")
        if not seen or seen[-1] != state:
            expect(not seen or order.index(state) > order.index(seen[-1]), f"{seen} then {state}")
            seen.append(state)
        return state == "done"

    wait_for("the job to be done", finished)
    done = api.call("getJob", id=job["id"]).json()
    expect(done["passes"] == SETTINGS["passes"], f"done after {done['passes']} passes")
    expect(done["worker"] == workers[0]["id"], "rendered by the local worker")
    expect({"resultExr", "resultPng"} <= set(done["links"]), f"links {done['links']}")

    # ---- Its events, from the start: the whole lifecycle, then the stream ends ----
    events = api.stream("jobEvents", id=job["id"])
    states = [data["state"] for _, kind, data in events if kind == "state"]
    expect(states == order, f"state events {states}")
    ids = [i for i, _, _ in events]
    expect(ids == sorted(ids) and len(set(ids)) == len(ids), "event ids increase")
    passes = [data["passes"] for _, kind, data in events if kind == "progress"]
    expect(passes and passes[-1] == SETTINGS["passes"], f"progress events {passes}")
    later = api.stream("jobEvents", id=job["id"], lastEventId=ids[1])
    expect([i for i, _, _ in later] == ids[2:], "lastEventId resumes after that event")

    # ---- The tiles and both results ----
    tiles = api.call("getTiles", id=job["id"], since=0).body
    magic, width, height, tile_size, _, count, version, flags = struct.unpack_from("<4s7I", tiles)
    expect(magic == b"PFT1" and (width, height) == (SETTINGS["width"], SETTINGS["height"]), "TileSet header")
    expect(count >= 1 and version >= 1 and flags == 0 and tile_size >= 8, f"{count} tiles, version {version}")
    exr = api.call("getResultExr", id=job["id"]).body
    expect(exr[:4] == b"\x76\x2f\x31\x01", "result.exr is an OpenEXR file")
    png = api.call("getResultPng", id=job["id"]).body
    expect(png[:8] == b"\x89PNG\r\n\x1a\n", "result.png is a PNG")
    expect(struct.unpack(">II", png[16:24]) == (SETTINGS["width"], SETTINGS["height"]), "the PNG's size")

    # ---- Listed by state and label; then deleted ----
    listed = api.call("listJobs", state="done", label=["suite=openapi"]).json()["jobs"]
    expect([j["id"] for j in listed] == [job["id"]], f"listJobs {listed}")
    expect(api.call("listJobs", state="failed").json()["jobs"] == [], "nothing failed")
    expect(api.call("deleteJob", id=job["id"]).status == 204, "deleteJob")
    gone = api.call("getJob", id=job["id"])
    expect(gone.status == 404 and gone.json()["error"]["code"] == "not_found", "deleted")
    print(f"job {job['id']}: {' -> '.join(seen)}, {len(events)} events, {count} tiles, "
          f"{len(exr)} bytes of EXR")


def main():
    server_bin, photonfarm_bin, source, work = sys.argv[1:5]
    with local_service.running_service(server_bin, photonfarm_bin, work, CLIENT, WORKER, "spec-worker",
                                       error=SpecError) as (url, _):
        api = SpecClient(os.path.join(source, "api", "openapi.yaml"), url,
                         {"clientToken": CLIENT, "workerToken": WORKER})
        with open(os.path.join(source, "scenes", "cornell_box.glb"), "rb") as f:
            drive(api, f.read())

if __name__ == "__main__":
    main()
