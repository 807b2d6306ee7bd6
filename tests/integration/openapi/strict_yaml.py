"""api/openapi.yaml read as YAML requires: a key twice in one mapping is an error.

PyYAML's safe_load keeps the last of two equal keys without a word, so a spec that
says '403' twice under one operation loses the first answer and still validates;
generators that read YAML strictly (ruamel.yaml, openapi-python-client) refuse the
file. The tests read the spec through load() here, so a duplicate fails them first.
"""

import yaml


class DuplicateKeyError(yaml.constructor.ConstructorError):
    pass


class StrictLoader(yaml.SafeLoader):
    """SafeLoader that raises on a repeated key, naming both lines. (Every mapping,
    also the top one, is built through construct_mapping; merge keys (<<) are left to
    SafeLoader, which lets an explicit key override a merged one.)"""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise DuplicateKeyError(
                    "while constructing a mapping", node.start_mark,
                    f"found the key {key!r} twice (first on line {seen[key] + 1})", key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


def load(path):
    with open(path, encoding="utf-8") as f:
        return yaml.load(f, Loader=StrictLoader)  # noqa: S506 (a SafeLoader subclass)


def loads(text):
    return yaml.load(text, Loader=StrictLoader)  # noqa: S506
