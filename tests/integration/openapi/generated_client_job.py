"""OpenApi.GeneratedPythonClientDrivesAJobAndABatch: a client that openapi-python-client
generated from api/openapi.yaml (generated_client.sh, with the generator's defaults)
drives the real photonfarm-server with a real `photonfarm worker` on loopback, using the
generated code only: upload a scene (a .gltf file set as multipart, the .glb as a raw
body, a self-contained .gltf as JSON), create a job and a batch of two frames, poll both
to done, download the job's EXR and the batch's zip, and read the typed error body of
a bad request.

It fails when the generated package lacks an operation it uses (create_job,
create_batch, ...), when a JSON answer comes back as anything but its generated model
(a dict, None: a schema the generator dropped), or when the generator warns about
anything beyond what it is known not to express (EXPECTED_WARNINGS). What it cannot
express is tested on the raw response, as docs/architecture.md ("Generated clients")
tells a user to do:
    - image/x-exr, image/png, application/zip and model/gltf-binary answers: it knows
      no media types but JSON, text/* and application/octet-stream, so it omits those
      answers (parsed is None; with raise_on_unexpected_status a 200 raises); the
      bytes are Response.content;
    - model/gltf-binary and application/zip request bodies: likewise; a .glb goes as
      application/octet-stream (a File), which the server reads the same;
    - PUT /leases/{id}/preview (image/png only): not generated (a worker route).

usage: generated_client_job.py SERVER_BINARY PHOTONFARM_BINARY SOURCE_DIR WORK_DIR
                               GENERATED_DIR GENERATE_LOG
"""

import base64
import builtins
import importlib
import io
import json
import os
import pathlib
import re
import sys
import zipfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "support"))
import local_service  # noqa: E402

CLIENT, WORKER = "generated-client", "generated-worker"
TIMEOUT = 200  # seconds for each wait (the job; then the batch) on llvmpipe, with a shared machine's margin
EXR_MAGIC = b"\x76\x2f\x31\x01"
# (method, path) of each operation the generator warns about, and why (see the docstring).
EXPECTED_WARNINGS = {
    ("POST", "/api/v1/scenes"): "model/gltf-binary and application/zip bodies",
    ("GET", "/api/v1/jobs/{id}/preview.png"): "an image/png answer",
    ("GET", "/api/v1/jobs/{id}/result.exr"): "an image/x-exr answer",
    ("GET", "/api/v1/jobs/{id}/result.png"): "an image/png answer",
    ("GET", "/api/v1/batches/{id}/results.zip"): "an application/zip answer",
    ("PUT", "/api/v1/leases/{id}/preview"): "an image/png body: not generated",
}
# The generated modules this test calls, by tag: a missing one is a dropped operation.
OPERATIONS = {
    "health": ["healthz", "readyz"],
    "workers": ["list_workers"],
    "scenes": ["upload_scene", "get_scene", "get_scene_file", "list_scenes"],
    "jobs": ["create_job", "get_job", "list_jobs", "get_result_exr", "delete_job"],
    "batches": ["create_batch", "get_batch", "get_batch_results", "get_batch_results_zip"],
}


class GeneratedClientError(AssertionError):
    pass


def expect(condition, message):
    if not condition:
        raise GeneratedClientError(message)


def wait_for(what, predicate, seconds=TIMEOUT, step=0.3):
    return local_service.wait_for(what, predicate, seconds, step, GeneratedClientError)


def check_generator_warnings(log_path):
    """Every operation the generator warned about is one it is known not to express."""
    with open(log_path, encoding="utf-8", errors="replace") as f:
        log = f.read()
    warned = set(re.findall(r"^WARNING parsing (GET|PUT|POST|DELETE|PATCH) (\S+) within", log, re.M))
    unexpected = warned - set(EXPECTED_WARNINGS)
    expect(not unexpected, f"the generator warned about {sorted(unexpected)}:\n{log[-4000:]}")
    expect(not re.search(r"^WARNING(?! parsing (GET|PUT|POST|DELETE|PATCH) )", log, re.M),
           f"the generator warned about something other than an operation:\n{log[-4000:]}")
    gone = set(EXPECTED_WARNINGS) - warned
    if gone:  # the pinned generator learnt something: the docs say otherwise
        print(f"note: the generator no longer warns about {sorted(gone)}; update EXPECTED_WARNINGS and docs")


def work_around_unimported_unset(generated_dir, types):
    """openapi-python-client 0.29.1 (its issue #1451, fix not released): an operation whose
    required request body has several media types (uploadScene: JSON, raw, multipart)
    gets `body: ... | Unset = UNSET` without an import of Unset, so its module fails to
    import with a NameError. The generated code stays as it is; where the bug shows, Unset
    is made a builtin before the import (a user adds `Unset` to the file's types import).
    Returns the modules it was needed for."""
    needing = []
    for path in sorted(pathlib.Path(generated_dir, "photonfarm_client", "api").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        if re.search(r"\|\s*Unset = UNSET", text) and not re.search(r"^from \.\.\.types import .*\bUnset\b",
                                                                     text, re.M):
            needing.append(f"{path.parent.name}.{path.stem}")
    if needing:
        builtins.Unset = types.Unset
        print(f"note: openapi-python-client's unimported Unset (its issue 1451) in {needing}: made a builtin")
    return needing


def load_client(generated_dir):
    """The generated package, and its operations by name; fails naming a missing one."""
    sys.path.insert(0, generated_dir)
    package = importlib.import_module("photonfarm_client")
    work_around_unimported_unset(generated_dir, importlib.import_module("photonfarm_client.types"))
    ops = {}
    for tag, names in OPERATIONS.items():
        for name in names:
            try:
                ops[name] = importlib.import_module(f"photonfarm_client.api.{tag}.{name}")
            except ModuleNotFoundError as e:
                raise GeneratedClientError(f"the generated client has no {tag}.{name}: {e}") from None
    models = importlib.import_module("photonfarm_client.models")
    types = importlib.import_module("photonfarm_client.types")
    return package, ops, models, types


def typed(response, statuses, model, what):
    """The parsed body of a documented answer, which must be the generated model."""
    statuses = (statuses,) if isinstance(statuses, int) else statuses
    expect(response.status_code in statuses,
           f"{what}: {response.status_code} (wanted {statuses}): {response.content[:300]!r}")
    expect(isinstance(response.parsed, model),
           f"{what}: parsed as {type(response.parsed).__name__}, not the generated {model.__name__}")
    return response.parsed


def self_contained_gltf(source):
    """scenes/cornell_box.gltf with its .bin inlined as a data URI (a model/gltf+json body)."""
    with open(os.path.join(source, "scenes", "cornell_box.gltf"), encoding="utf-8") as f:
        document = json.load(f)
    for buffer in document["buffers"]:
        with open(os.path.join(source, "scenes", buffer["uri"]), "rb") as f:
            buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(f.read()).decode()
    return document


def drive(package, ops, m, t, url, source):
    api = package.AuthenticatedClient(base_url=url, token=CLIENT, raise_on_unexpected_status=True, timeout=60)
    # The answers it cannot type (binary media types) are omitted from the generated
    # parsers, so with raise_on_unexpected_status their 200 would raise: a second client.
    raw = package.AuthenticatedClient(base_url=url, token=CLIENT, timeout=60)

    # ---- The server is up and the worker registered ----
    typed(ops["healthz"].sync_detailed(client=api), 200, m.Health, "healthz")
    wait_for("readyz", lambda: ops["readyz"].sync_detailed(client=raw).status_code == 200)
    workers = wait_for("the worker to register",
                       lambda: typed(ops["list_workers"].sync_detailed(client=api), 200, m.WorkerList,
                                     "listWorkers").workers)
    expect(isinstance(workers[0], m.WorkerStatus), f"listWorkers items are {type(workers[0]).__name__}")

    # ---- Upload: a file set as multipart, the .glb raw, a .gltf as JSON ----
    with open(os.path.join(source, "scenes", "cornell_box.gltf"), "rb") as g, \
            open(os.path.join(source, "scenes", "cornell_box.bin"), "rb") as b:
        files = m.SceneUpload(file=[t.File(payload=g, file_name="cornell_box.gltf", mime_type="model/gltf+json"),
                                    t.File(payload=b, file_name="cornell_box.bin",
                                           mime_type="application/octet-stream")])
        packed = typed(ops["upload_scene"].sync_detailed(client=api, body=files), (200, 201), m.Scene,
                       "uploadScene (multipart)")
    expect(packed.format_ == m.SceneFormat.GLB and packed.triangles > 0, f"the file set's scene: {packed}")
    with open(os.path.join(source, "scenes", "cornell_box.glb"), "rb") as f:
        glb = f.read()
    scene = typed(ops["upload_scene"].sync_detailed(client=api, body=t.File(payload=io.BytesIO(glb))),
                  (200, 201), m.Scene, "uploadScene (.glb)")
    again = ops["upload_scene"].sync_detailed(client=api, body=t.File(payload=io.BytesIO(glb)))
    expect(typed(again, 200, m.Scene, "uploadScene (the .glb again)").id == scene.id, "the same scene by hash")
    inline = typed(ops["upload_scene"].sync_detailed(client=api, body=m.GltfDocument.from_dict(
        self_contained_gltf(source))), (200, 201), m.Scene, "uploadScene (model/gltf+json)")
    expect(inline.format_ == m.SceneFormat.GLTF, f"the .gltf body's scene: {inline}")
    expect(typed(ops["get_scene"].sync_detailed(scene.id, client=api), 200, m.Scene, "getScene").id == scene.id,
           "getScene names another scene")
    listed = typed(ops["list_scenes"].sync_detailed(client=api), 200, m.SceneList, "listScenes").scenes
    expect({scene.id, packed.id, inline.id} <= {s.id for s in listed}, "listScenes lists the uploads")
    # A .gltf scene's file is JSON, typed; a .glb's is model/gltf-binary: raw bytes (the
    # generated parser would read any 200 as the JSON one, so ask through its httpx client).
    document = typed(ops["get_scene_file"].sync_detailed(inline.id, client=api), 200, m.GltfDocument,
                     "getSceneFile (.gltf)")
    expect(document.asset.version == "2.0", f"the .gltf's asset: {document.asset}")
    file = raw.get_httpx_client().get(f"/api/v1/scenes/{scene.id}/file")
    expect(file.status_code == 200 and file.headers["content-type"].startswith("model/gltf-binary")
           and file.content == glb, f"getSceneFile (.glb): {file.status_code} {file.headers.get('content-type')}")

    # ---- The typed error body of bad requests ----
    bad = ops["create_job"].sync_detailed(client=api, body=m.JobCreate(
        scene=scene.id, settings=m.RenderSettings(width=0, height=32, passes=2)))
    error = typed(bad, (400, 422), m.Error, "createJob with width 0")
    expect(isinstance(error.error.code, m.ErrorErrorCode), f"the error code is {type(error.error.code).__name__}")
    expect("width" in error.error.message or "width" in json.dumps(error.error.details),
           f"the error names width: {error.error.to_dict()}")
    print(f"width 0: {bad.status_code} {error.error.code.value}: {error.error.message}")
    unknown = ops["create_job"].sync_detailed(client=api, body=m.JobCreate(scene="0" * 64))
    expect(typed(unknown, 422, m.Error, "createJob with an unknown scene").error.code
           == m.ErrorErrorCode.UNKNOWN_SCENE, f"an unknown scene: {unknown.content[:300]!r}")

    # ---- A job and a batch of two frames, with small settings ----
    settings = m.RenderSettings(width=32, height=32, passes=2, photons=2000, seed=7)
    labels = m.Labels.from_dict({"suite": "generated"})
    request = m.JobCreate(scene=scene.id, settings=settings, name="generated client", labels=labels)
    created = ops["create_job"].sync_detailed(client=api, body=request, idempotency_key="generated-job")
    job = typed(created, 201, m.Job, "createJob")
    expect(job.state == m.JobState.QUEUED and job.passes_total == 2, f"a new job: {job.to_dict()}")
    expect(isinstance(job.settings, m.RenderSettings) and job.settings.width == 32, f"its settings {job.settings}")
    replay = ops["create_job"].sync_detailed(client=api, body=request, idempotency_key="generated-job")
    expect(typed(replay, 200, m.Job, "createJob (replayed)").id == job.id, "the replay answers the same job")
    frames = m.FrameSpecType0(cameras=[0, 0])
    batch = typed(ops["create_batch"].sync_detailed(client=api, body=m.BatchCreate(
        scene=scene.id, settings=settings, frames=frames, name="generated batch", labels=labels)),
        201, m.Batch, "createBatch")
    expect(batch.frames == 2 and len(batch.jobs) == 2, f"a batch of two frames: {batch.to_dict()}")
    expect(isinstance(batch.state, m.BatchState), f"the batch's state is {type(batch.state).__name__}")

    # ---- Poll both to done ----
    def job_done():
        state = typed(ops["get_job"].sync_detailed(job.id, client=api), 200, m.Job, "getJob").state
        expect(state in (m.JobState.QUEUED, m.JobState.LEASED, m.JobState.RUNNING, m.JobState.DONE),
               f"the job became {state}")
        return state == m.JobState.DONE

    def batch_done():
        got = typed(ops["get_batch"].sync_detailed(batch.id, client=api), 200, m.Batch, "getBatch")
        expect(got.state in (m.BatchState.QUEUED, m.BatchState.RUNNING, m.BatchState.DONE),
               f"the batch became {got.state}")
        return got.state == m.BatchState.DONE

    wait_for("the job to be done", job_done)
    wait_for("the batch to be done", batch_done)
    done = typed(ops["get_job"].sync_detailed(job.id, client=api), 200, m.Job, "getJob")
    expect(done.passes == 2 and done.worker == workers[0].id, f"done: {done.to_dict()}")
    expect(isinstance(done.links, m.JobLinks) and done.links.result_exr == f"/api/v1/jobs/{job.id}/result.exr",
           f"links {done.links.to_dict()}")
    jobs = typed(ops["list_jobs"].sync_detailed(client=api, state=m.JobState.DONE, label=["suite=generated"]),
                 200, m.JobList, "listJobs").jobs
    expect({job.id, *batch.jobs} == {j.id for j in jobs}, f"listJobs: {[j.id for j in jobs]}")

    # ---- The EXR and the zip: raw bytes (the generator types no image/x-exr, application/zip) ----
    exr = ops["get_result_exr"].sync_detailed(job.id, client=raw)
    expect(exr.status_code == 200 and exr.headers["content-type"] == "image/x-exr"
           and exr.content[:4] == EXR_MAGIC, f"getResultExr: {exr.status_code} {exr.content[:16]!r}")
    results = typed(ops["get_batch_results"].sync_detailed(batch.id, client=api), 200, m.BatchResults,
                    "getBatchResults")
    expect([f.state for f in results.frames] == [m.JobState.DONE] * 2, f"frames {results.to_dict()}")
    archive = ops["get_batch_results_zip"].sync_detailed(batch.id, client=raw)
    expect(archive.status_code == 200 and archive.headers["content-type"] == "application/zip",
           f"getBatchResultsZip: {archive.status_code} {archive.headers.get('content-type')}")
    with zipfile.ZipFile(io.BytesIO(archive.content)) as z:
        names = z.namelist()
        expect(names == [f.name for f in results.frames] and len(names) == 2, f"the zip holds {names}")
        expect(all(z.read(n)[:4] == EXR_MAGIC for n in names), "every frame in the zip is an EXR")

    # ---- A typed 404 after a delete ----
    expect(ops["delete_job"].sync_detailed(job.id, client=api).status_code == 204, "deleteJob")
    gone = typed(ops["get_job"].sync_detailed(job.id, client=api), 404, m.Error, "getJob (deleted)")
    expect(gone.error.code == m.ErrorErrorCode.NOT_FOUND, f"deleted: {gone.to_dict()}")
    print(f"job {job.id} and batch {batch.id} ({', '.join(names)}) done; {len(exr.content)} bytes of EXR, "
          f"{len(archive.content)} bytes of zip")


def main():
    server_bin, photonfarm_bin, source, work, generated_dir, generate_log = sys.argv[1:7]
    check_generator_warnings(generate_log)
    package, ops, models, types = load_client(generated_dir)
    with local_service.running_service(server_bin, photonfarm_bin, work, CLIENT, WORKER, "generated-worker",
                                       error=GeneratedClientError) as (url, _):
        drive(package, ops, models, types, url, source)


if __name__ == "__main__":
    main()
