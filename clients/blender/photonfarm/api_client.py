"""The REST calls of api/openapi.yaml the add-on makes, on urllib alone (Blender's own
Python has no other HTTP client for sure). Nothing here touches bpy: the submission's
worker thread calls it. Every failure becomes a FarmError whose message says what a
person can do about it."""

import json
import socket
import urllib.error
import urllib.parse
import urllib.request


class FarmError(Exception):
    """kind: unreachable, unauthorized, refused_scene, busy, not_found, http."""

    def __init__(self, kind, message, status=None, code=None):
        super().__init__(message)
        self.kind, self.status, self.code = kind, status, code


def _error_body(raw):
    try:
        error = json.loads(raw)["error"]
        return error.get("code"), error.get("message") or ""
    except (ValueError, KeyError, TypeError):
        return None, raw[:200].decode("utf-8", "replace")


class Client:
    def __init__(self, url, token, timeout=15.0):
        if not url.startswith(("http://", "https://")):
            raise FarmError("unreachable", f"the server URL {url!r} must start with http:// or https:// "
                                           "(set it in the photonfarm add-on preferences)")
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout

    # ---- The plumbing: one request, its errors turned into FarmError ----

    def open(self, method, path, body=None, content_type=None, headers=None, timeout=None):
        """The open response (the caller reads and closes it); raises FarmError."""
        request = urllib.request.Request(self.url + path, data=body, method=method)
        if self.token:
            request.add_header("Authorization", "Bearer " + self.token)
        if content_type:
            request.add_header("Content-Type", content_type)
        for name, value in (headers or {}).items():
            request.add_header(name, value)
        try:
            return urllib.request.urlopen(request, timeout=timeout or self.timeout)
        except urllib.error.HTTPError as e:
            raise self._http_error(e, path) from None
        except (urllib.error.URLError, socket.timeout, ConnectionError) as e:
            reason = getattr(e, "reason", e)
            raise FarmError("unreachable", f"the photonfarm server at {self.url} is unreachable ({reason}): "
                                           "is it running, and is the server URL in the add-on "
                                           "preferences right?") from None

    def _http_error(self, e, path):
        code, message = _error_body(e.read())
        status = e.code
        if status == 401:
            return FarmError("unauthorized", f"the server refused the client token ({message or 'unauthorized'}): "
                                             "set the right one in the photonfarm add-on preferences",
                             status, code)
        if status == 403:
            return FarmError("unauthorized", f"this token may not do that ({message}): the add-on needs a client "
                                             "token, not a worker token", status, code)
        if status in (429, 503, 507):
            retry = e.headers.get("Retry-After")
            later = f", retry in {retry} s" if retry else ""
            return FarmError("busy", f"the server is busy ({message}{later})", status, code)
        if status == 404:
            return FarmError("not_found", f"{path}: {message or 'not found'}", status, code)
        if status == 422 and code == "invalid_scene":
            return FarmError("refused_scene", f"the server refused the scene: {message}", status, code)
        return FarmError("http", f"the server answered {status} {code or ''} to {path}: {message}", status, code)

    def call(self, method, path, payload=None, headers=None):
        """A JSON request and its JSON answer."""
        body = json.dumps(payload).encode() if payload is not None else None
        with self.open(method, path, body, "application/json" if body is not None else None, headers) as r:
            return json.loads(r.read() or b"null")

    def get_bytes(self, path):
        with self.open("GET", path, timeout=max(self.timeout, 120)) as r:
            return r.read()

    # ---- Scenes ----

    def scene(self, scene_id):
        """The scene this client already stored under that hash, or None."""
        try:
            return self.call("GET", "/api/v1/scenes/" + scene_id)
        except FarmError as e:
            if e.kind == "not_found":
                return None
            raise

    def upload_scene(self, glb):
        with self.open("POST", "/api/v1/scenes", glb, "model/gltf-binary", timeout=max(self.timeout, 300)) as r:
            return json.loads(r.read())

    # ---- Jobs and batches ----

    def create_job(self, request, idempotency_key):
        return self.call("POST", "/api/v1/jobs", request, {"Idempotency-Key": idempotency_key})

    def create_batch(self, request, idempotency_key):
        return self.call("POST", "/api/v1/batches", request, {"Idempotency-Key": idempotency_key})

    def job(self, job_id):
        return self.call("GET", "/api/v1/jobs/" + job_id)

    def batch(self, batch_id):
        return self.call("GET", "/api/v1/batches/" + batch_id)

    def cancel(self, kind, some_id):
        """kind: jobs or batches. A job already finished answers 409, reported as such."""
        return self.call("POST", f"/api/v1/{kind}/{some_id}/cancel", {})

    def tiles(self, job_id, since):
        return self.get_bytes(f"/api/v1/jobs/{job_id}/tiles?since={int(since)}")

    def result_exr(self, job_id):
        return self.get_bytes(f"/api/v1/jobs/{job_id}/result.exr")

    def events(self, kind, some_id, last_event_id):
        """The open event stream of a job or batch (kind: jobs or batches), from after that
        event; read it with event_stream.read_events. No read timeout beyond the socket's:
        the server sends each pass's progress."""
        query = "?" + urllib.parse.urlencode({"lastEventId": last_event_id}) if last_event_id else ""
        return self.open("GET", f"/api/v1/{kind}/{some_id}/events{query}",
                         headers={"Accept": "text/event-stream"}, timeout=max(self.timeout, 300))

    def browser_link(self, job_id):
        """The browser client (web/) opened on this job."""
        return f"{self.url}/#job={job_id}"
