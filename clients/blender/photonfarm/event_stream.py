"""Server-sent events as the server writes them (server/handlers/event_stream.cpp):
"id: N", "event: KIND", "data: JSON" lines, a blank line ending each event."""

import json


def read_events(response):
    """Yields (id, kind, data) until the stream ends; data is the parsed JSON."""
    event_id, kind, data = None, "message", []
    for raw in response:
        line = raw.decode("utf-8", "replace").rstrip("\r\n")
        if not line:
            if data:
                yield event_id, kind, json.loads("\n".join(data))
            event_id, kind, data = None, "message", []
        elif line.startswith(":"):
            continue  # a comment: the server's keep-alive
        else:
            field, _, value = line.partition(":")
            value = value[1:] if value.startswith(" ") else value
            if field == "id":
                event_id = int(value)
            elif field == "event":
                kind = value
            elif field == "data":
                data.append(value)
