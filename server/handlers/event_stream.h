// Server-sent events from the events table, shared by a job's and a batch's stream:
// every stored event of the stream with an id greater than Last-Event-ID (header, or
// ?lastEventId= for clients that cannot set headers), then new ones as they are
// stored, until the stream's owner is finished and everything has been sent. Events
// live in SQLite, so a client that reconnects — even to a restarted server — resumes
// exactly where it stopped.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <httplib.h>

#include "router.h"

namespace pf::server {

// Last-Event-ID or ?lastEventId=, 0 when neither; 400 when it is not a whole number ≥ 0.
int64_t lastEventId(const httplib::Request& req);

// Streams the events of streamId (a job or batch id) after `after` into res. finished
// is asked before each read of the table, so the last events are never missed.
void streamStoredEvents(Context& ctx, httplib::Response& res, const std::string& streamId, int64_t after,
                        std::function<bool()> finished);

}  // namespace pf::server
