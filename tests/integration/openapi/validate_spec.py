"""OpenApi.ValidOpenApi31: api/openapi.yaml is one self-contained, strictly valid
OpenAPI 3.1 document that client generators can read.

    1. YAML with duplicate keys refused (strict_yaml.py), then openapi-spec-validator;
    2. every $ref is local ('#/...'): no file beside the spec is needed;
    3. components/schemas/RenderSettings is the copy scripts/sync-openapi-settings makes
       of api/render_settings.schema.json, compared as parsed data (the script's --check,
       OpenApi.SettingsCopyIsCurrent, compares the text);
    4. every binary body and multipart part is `type: string, format: binary` beside its
       media type (contentMediaType for 3.1 readers, format: binary for generators,
       which treat only that as a file);
    5. every operation has a unique operationId and declared tags, and every 2xx answer
       is typed: JSON bodies a named component (or an object with properties), others
       a string (binary unless text/*); no content only for 204.

usage: validate_spec.py SPEC SETTINGS_SCHEMA SYNC_SCRIPT
"""

import importlib.machinery
import importlib.util
import json
import pathlib
import sys

from openapi_spec_validator import validate
from openapi_spec_validator.validation import OpenAPIV31SpecValidator

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import strict_yaml  # noqa: E402

METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")
problems = []


def problem(where, what):
    problems.append(f"{where}: {what}")


def walk(node, path=("#",)):
    """(path, node) for every mapping in the document."""
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            yield from walk(v, path + (str(k),))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from walk(v, path + (str(i),))


def resolve(spec, node):
    while isinstance(node, dict) and "$ref" in node:
        target = spec
        for part in node["$ref"].lstrip("#/").split("/"):
            target = target[part.replace("~1", "/").replace("~0", "~")]
        node = target
    return node


def is_json(media_type):
    return media_type == "application/json" or media_type.endswith("+json")


def check_binary(spec, where, media_type, schema):
    """A non-JSON, non-text body: a binary string (a multipart body: binary parts)."""
    if media_type == "multipart/form-data":
        for name, part in resolve(spec, schema).get("properties", {}).items():
            part = resolve(spec, part)
            item = resolve(spec, part.get("items", {})) if part.get("type") == "array" else part
            if item.get("type") == "string" and item.get("format") != "binary":
                problem(f"{where}/{name}", "a multipart file part without format: binary")
        return
    if is_json(media_type) or media_type.startswith("text/"):
        return
    target = resolve(spec, schema)
    if target.get("type") != "string" or target.get("format") != "binary" or "contentMediaType" not in target:
        problem(where, f"{media_type}: a binary body must be type: string, format: binary, contentMediaType")


def check_typed_2xx(spec, where, code, response):
    response = resolve(spec, response)
    content = response.get("content")
    if not content:
        if code != "204":
            problem(where, f"{code} has no body (only 204 may)")
        return
    for media_type, media in content.items():
        schema = media.get("schema")
        if schema is None:
            problem(f"{where}/{media_type}", "no schema")
        elif is_json(media_type):
            target = resolve(spec, schema)
            if target.get("type") != "object" or not target.get("properties"):
                problem(f"{where}/{media_type}", f"{schema.get('$ref', 'inline')}: a JSON answer that is not an "
                        "object with properties")
        elif resolve(spec, schema).get("type") != "string":
            problem(f"{where}/{media_type}", "a non-JSON answer that is not a string")


def main():
    spec_path, settings_path, sync_script = sys.argv[1:4]

    # ---- 1. Strict YAML, then the validator ----
    try:
        strict_yaml.loads("a: 1\nb: 2\na: 3\n")
        sys.exit("strict_yaml accepted a duplicate key: the check below would prove nothing")
    except strict_yaml.DuplicateKeyError:
        pass
    try:
        spec = strict_yaml.load(spec_path)
    except strict_yaml.DuplicateKeyError as e:
        sys.exit(f"{spec_path}: not valid YAML: {e}")
    if spec.get("openapi", "").split(".")[:2] != ["3", "1"]:
        sys.exit(f"{spec_path}: openapi is {spec.get('openapi')!r}, not 3.1")
    validate(spec, base_uri=pathlib.Path(spec_path).resolve().as_uri(), cls=OpenAPIV31SpecValidator)

    # ---- 2. Self-contained ----
    for path, node in walk(spec):
        ref = node.get("$ref")
        if isinstance(ref, str) and not ref.startswith("#/"):
            problem("/".join(path), f"$ref {ref!r} leaves the document")
        elif isinstance(ref, str):
            try:
                resolve(spec, node)
            except (KeyError, IndexError):
                problem("/".join(path), f"$ref {ref!r} names nothing")

    # ---- 3. The settings copy ----
    loader = importlib.machinery.SourceFileLoader("sync_openapi_settings", sync_script)
    sync = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(sync)
    with open(settings_path, encoding="utf-8") as f:
        wanted = sync.components(json.load(f))
    for name, schema in wanted.items():
        got = spec["components"]["schemas"].get(name)
        if json.dumps(got, sort_keys=True) != json.dumps(schema, sort_keys=True):
            problem(f"#/components/schemas/{name}", "differs from api/render_settings.schema.json "
                    "(run scripts/sync-openapi-settings)")

    # ---- 4 and 5. Bodies and operations ----
    tags = {t["name"] for t in spec.get("tags", [])}
    operation_ids = {}
    for route, item in spec["paths"].items():
        for method in METHODS:
            op = item.get(method)
            if op is None:
                continue
            where = f"{method.upper()} {route}"
            op_id = op.get("operationId")
            if not op_id:
                problem(where, "no operationId")
            elif op_id in operation_ids:
                problem(where, f"operationId {op_id} is also {operation_ids[op_id]}'s")
            operation_ids[op_id] = where
            if not op.get("tags") or set(op["tags"]) - tags:
                problem(where, f"tags {op.get('tags')} (declared: {sorted(tags)})")
            body = resolve(spec, op.get("requestBody", {}))
            for media_type, media in body.get("content", {}).items():
                check_binary(spec, f"{where} request", media_type, media.get("schema", {}))
            for code, response in op.get("responses", {}).items():
                for media_type, media in resolve(spec, response).get("content", {}).items():
                    check_binary(spec, f"{where} {code}", media_type, media.get("schema", {}))
                if str(code).startswith("2"):
                    check_typed_2xx(spec, where, str(code), response)
    for path, node in walk(spec):
        if "contentMediaType" in node and not is_json(node["contentMediaType"]) and node.get("format") != "binary":
            problem("/".join(path), f"contentMediaType {node['contentMediaType']} without format: binary")

    if problems:
        sys.exit(f"{spec_path}:\n  " + "\n  ".join(problems))
    print(f"{spec_path}: valid OpenAPI {spec['openapi']}, no duplicate keys, self-contained, "
          f"{len(operation_ids)} operations with ids, tags and typed 2xx answers")


if __name__ == "__main__":
    main()
