"""A photonfarm client made from api/openapi.yaml alone, at run time.

Beside the generated client of OpenApi.GeneratedPythonClientDrivesAJobAndABatch
(generated_client_job.py: openapi-python-client's code, which proves a generator can
read the spec), this one checks the server against the spec: it cannot drift from the
spec because it holds nothing else, and it validates what a generated client does not
(every request and answer against its schema, headers, the event stream). Every path,
method, parameter (and where it goes: path, query or header), request content type,
security scheme and response is looked up by operationId in the spec; nothing about
the API is spelled here. Requests are checked against the spec before they are sent
and every answer after: an undeclared status, content type or a JSON body that does
not match its schema fails the call.

Uses only the standard library and what the pinned openapi-spec-validator brings
(PyYAML, jsonschema with openapi-schema-validator's OAS 3.1 dialect), in the venv of
tests/support/python-venv.sh.
"""

import json
import os
import urllib.error
import urllib.parse
import urllib.request

from openapi_schema_validator import OAS31Validator

import strict_yaml

METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")


class SpecError(AssertionError):
    """The server's answer (or the caller's request) is not what the spec says."""


class Response:
    def __init__(self, operation, status, headers, body):
        self.operation = operation
        self.status = status
        self.headers = headers
        self.body = body

    def json(self):
        return json.loads(self.body)

    def header(self, name):
        return self.headers.get(name)


class _Documents:
    """The spec (and any file it $refs: none now), with every $ref inlined, so a schema
    handed to the validator is self-contained."""

    def __init__(self, spec_path):
        self.root = os.path.abspath(spec_path)
        self.cache = {}

    def load(self, path):
        if path not in self.cache:
            with open(path, encoding="utf-8") as f:
                self.cache[path] = strict_yaml.loads(f.read()) if path.endswith((".yaml", ".yml")) else json.load(f)
        return self.cache[path]

    def resolve(self, node, path=None, seen=()):
        path = path or self.root
        if isinstance(node, list):
            return [self.resolve(v, path, seen) for v in node]
        if not isinstance(node, dict):
            return node
        if "$ref" in node:
            ref = node["$ref"]
            file_part, _, pointer = ref.partition("#")
            target_path = os.path.join(os.path.dirname(path), file_part) if file_part else path
            key = (target_path, pointer)
            if key in seen:
                raise SpecError(f"{ref}: a $ref cycle ({' -> '.join(p for _, p in seen)})")
            target = self.load(target_path)
            for part in [p for p in pointer.split("/") if p]:
                part = part.replace("~1", "/").replace("~0", "~")
                target = target[int(part)] if isinstance(target, list) else target[part]
            resolved = self.resolve(target, target_path, seen + (key,))
            siblings = {k: v for k, v in node.items() if k != "$ref"}
            if siblings and isinstance(resolved, dict):  # 3.1 allows keywords beside $ref
                resolved = {**resolved, **self.resolve(siblings, path, seen)}
            return resolved
        # An inlined document's own $id/$schema would re-base nothing now (no $ref is
        # left), but a relative $id confuses validators: drop them.
        return {k: self.resolve(v, path, seen) for k, v in node.items() if k not in ("$id", "$schema")}


class SpecClient:
    """client.call("getJob", id=job_id) -> Response, everything else from the spec.

    tokens maps a security scheme's name (components.securitySchemes) to its bearer
    token; an operation is sent with the token of the first requirement it lists that
    a token is known for (none for `security: []`)."""

    def __init__(self, spec_path, base_url, tokens):
        self.docs = _Documents(spec_path)
        self.spec = self.docs.load(self.docs.root)
        self.tokens = tokens
        server = urllib.parse.urlsplit(self.spec["servers"][0]["url"])
        target = urllib.parse.urlsplit(base_url)
        # The spec's server names the path prefix; the test names host and port.
        self.base = urllib.parse.urlunsplit((target.scheme, target.netloc, server.path.rstrip("/"), "", ""))
        self.operations = {}
        for path, item in self.spec["paths"].items():
            shared = item.get("parameters", [])
            for method in METHODS:
                if method not in item:
                    continue
                op = item[method]
                params = {}
                for p in shared + op.get("parameters", []):
                    p = self.docs.resolve(p)
                    params[p["name"]] = p
                op_id = op["operationId"]
                if op_id in self.operations:
                    raise SpecError(f"operationId {op_id} twice")
                self.operations[op_id] = {
                    "method": method.upper(),
                    "path": path,
                    "parameters": params,
                    "requestBody": self.docs.resolve(op["requestBody"]) if "requestBody" in op else None,
                    "responses": {str(k): self.docs.resolve(v) for k, v in op["responses"].items()},
                    "security": op.get("security", self.spec.get("security", [])),
                }

    # ---- building a request ----
    def _validate(self, schema, value, what):
        errors = sorted(OAS31Validator(schema).iter_errors(value), key=lambda e: list(e.path))
        if errors:
            raise SpecError(f"{what}: " + "; ".join(f"{list(e.path)}: {e.message}" for e in errors[:5]))

    def _request(self, op_id, body, content_type, params):
        if op_id not in self.operations:
            raise SpecError(f"no operation {op_id} in the spec")
        op = self.operations[op_id]
        unknown = set(params) - set(op["parameters"])
        if unknown:
            raise SpecError(f"{op_id}: parameters {sorted(unknown)} are not in the spec")
        path, query, headers = op["path"], [], {}
        for name, p in op["parameters"].items():
            if name not in params:
                if p.get("required"):
                    raise SpecError(f"{op_id}: parameter {name} is required")
                continue
            value = params[name]
            self._validate(p.get("schema", {}), value, f"{op_id} parameter {name}")
            where = p["in"]
            if where == "path":
                path = path.replace("{" + name + "}", urllib.parse.quote(str(value), safe=""))
            elif where == "query":
                explode = p.get("explode", p.get("style", "form") == "form")
                if isinstance(value, list) and explode:
                    query += [(name, str(v)) for v in value]
                elif isinstance(value, list):
                    query.append((name, ",".join(map(str, value))))
                else:
                    query.append((name, str(value)))
            elif where == "header":
                headers[name] = str(value)
            else:
                raise SpecError(f"{op_id}: parameters in {where} are not supported by this client")
        data = None
        request_body = op["requestBody"]
        if body is not None:
            if not request_body:
                raise SpecError(f"{op_id} takes no body")
            content = request_body["content"]
            if content_type is None:
                content_type = "application/json" if "application/json" in content else next(iter(content))
            if content_type not in content:
                raise SpecError(f"{op_id}: {content_type} is not among {sorted(content)}")
            if content_type == "application/json":
                self._validate(content[content_type].get("schema", {}), body, f"{op_id} request body")
                data = json.dumps(body).encode()
            else:
                data = body
            headers["Content-Type"] = content_type
        elif request_body and request_body.get("required"):
            raise SpecError(f"{op_id}: a request body is required")
        for requirement in op["security"]:
            scheme = next((s for s in requirement if s in self.tokens), None)
            if scheme:
                headers["Authorization"] = "Bearer " + self.tokens[scheme]
                break
        url = self.base + path + ("?" + urllib.parse.urlencode(query) if query else "")
        return op, urllib.request.Request(url, data=data, method=op["method"], headers=headers)

    # ---- checking the answer ----
    def _check(self, op_id, op, status, headers, body):
        declared = op["responses"].get(str(status)) or op["responses"].get(f"{str(status)[0]}XX") or \
            op["responses"].get("default")
        if declared is None:
            raise SpecError(f"{op_id} answered {status}, which the spec does not declare: {body[:300]!r}")
        content = declared.get("content")
        if not content:
            if body:
                raise SpecError(f"{op_id} {status}: a body where the spec declares none")
            return
        media = (headers.get("Content-Type") or "").split(";")[0].strip()
        if media not in content:
            raise SpecError(f"{op_id} {status}: Content-Type {media!r}, the spec says one of {sorted(content)}")
        schema = content[media].get("schema", {})
        if media.endswith("json"):
            try:
                value = json.loads(body)
            except ValueError as e:
                raise SpecError(f"{op_id} {status}: {media} that is no JSON: {e}") from e
            self._validate(schema, value, f"{op_id} {status} body")

    def call(self, op_id, body=None, content_type=None, **params):
        op, request = self._request(op_id, body, content_type, params)
        try:
            with urllib.request.urlopen(request, timeout=60) as r:
                status, headers, data = r.status, r.headers, r.read()
        except urllib.error.HTTPError as e:
            status, headers, data = e.code, e.headers, e.read()
        self._check(op_id, op, status, headers, data)
        return Response(op_id, status, headers, data)

    def stream(self, op_id, **params):
        """A text/event-stream operation read to its end: [(id, event, data JSON)]."""
        op, request = self._request(op_id, None, None, params)
        events, block = [], {}
        with urllib.request.urlopen(request, timeout=120) as r:
            self._check(op_id, op, r.status, r.headers, b"")  # the stream's body is checked per event
            for raw in r:
                line = raw.decode("utf-8").rstrip("\r\n")
                if not line:
                    if "event" in block:
                        events.append((int(block.get("id", 0)), block["event"], json.loads(block.get("data", "null"))))
                    block = {}
                elif not line.startswith(":"):
                    field, _, value = line.partition(":")
                    block[field] = value[1:] if value.startswith(" ") else value
        return events

    def schema(self, name):
        """components.schemas[name], resolved."""
        return self.docs.resolve(self.spec["components"]["schemas"][name])
