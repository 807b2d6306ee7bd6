// photonfarm submit SCENE --server URL [options]: upload a scene to a photonfarm server
// (a .gltf with its files) and queue it as one job, or as a batch of frames (--cameras,
// --transforms, --animation-frames); with --wait, follow the job's or batch's
// server-sent events (reconnecting with Last-Event-ID) and download each finished frame
// into --output.
// Four steps on the typed API (api/job_contract.h): parse the command line into a
// JobCreate or BatchCreate, submit it (upload the scene, create), watch it to the end,
// report. The idempotency key is the hash of the scene id and the request body, so
// running the same command again answers the same job or batch instead of queueing a
// second one.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "api/client/server_client.h"
#include "api/events.h"
#include "api/job_contract.h"
#include "api/paths.h"
#include "cli/commands.h"
#include "cli/scene_upload.h"
#include "cli/settings_flags.h"
#include "common/args.h"
#include "common/backoff.h"
#include "common/error.h"
#include "common/sha256.h"

namespace pf::cli {
namespace {

const char* kUsage =
    "usage: photonfarm submit SCENE.glb|SCENE.gltf --server URL [options]\n"
    "  --token T                  client token (PHOTONFARM_CLIENT_TOKEN)\n"
    "  --width N --passes N ...   the render settings flags below, --settings FILE.json\n"
    "  --priority N --name S      job or batch priority (-100..100) and name\n"
    "  --label k=v                a label (repeatable)\n"
    "  --cameras all|0,2,5        a batch: one frame per camera\n"
    "  --transforms FILE.json     a batch: one frame per camera-to-world matrix (16 numbers, column-major)\n"
    "  --animation-frames START:END:FPS[:INDEX]  a batch: the frames of a glTF animation\n"
    "  --wait                     follow progress until every frame is finished\n"
    "  --output DIR               with --wait: download result.exr or frame-00000.exr ... into DIR\n"
    "  --json                     print one JSON summary on stdout\n"
    "exit codes: 0 ok, 1 a frame failed (or the server is away), 2 bad usage or settings, 3 the scene was refused\n";

// What the command line asks for.
struct SubmitRequest {
    std::string url, token, scenePath;
    bool wait = false, json = false;
    std::optional<std::string> output;
    api::CreateCommon body;                // scene set once it is uploaded
    std::optional<api::FrameSpec> frames;  // a batch when present
    bool batch() const { return frames.has_value(); }
    // The create body as sent, for the given scene.
    nlohmann::json createBody(const std::string& sceneId) const {
        if (frames) {
            api::BatchCreate b;
            static_cast<api::CreateCommon&>(b) = body;
            b.scene = sceneId;
            b.frames = *frames;
            return b.toJson();
        }
        api::JobCreate j;
        static_cast<api::CreateCommon&>(j) = body;
        j.scene = sceneId;
        return j.toJson();
    }
};

// What the server made of it.
struct Submission {
    std::string sceneId, id, self;  // self: the job's or batch's path
    bool replayed = false;
    std::vector<std::string> jobIds;  // frame → job id, in frame order (a lone job is frame 0)
};

// What watching it to the end saw.
struct Outcome {
    std::map<int, api::JobState> states;  // frame → last state seen
    std::map<int, std::string> files;     // frame → downloaded file
    int code = kExitOk;
};

std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SettingsError("photonfarm submit: cannot read " + path.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::unique_ptr<api::ServerClient> connect(const std::string& url, const std::string& token) {
    if (!api::ServerClient::usableUrl(url))
        throw SettingsError("photonfarm submit: --server " + url + " is not a usable URL");
    return std::make_unique<api::ServerClient>(url, token, "", api::ClientTimeouts{5, 60, 1e6});
}

// The frames flag as the API's FrameSpec; nullopt: no frames flag (one job).
std::optional<api::FrameSpec> framesFrom(const Args& args) {
    int given = 0;
    for (const char* f : {"--cameras", "--transforms", "--animation-frames"}) given += args.value(f) ? 1 : 0;
    if (given > 1) throw SettingsError("photonfarm submit: give one of --cameras, --transforms, --animation-frames");
    api::FrameSpec frames;
    if (auto v = args.value("--cameras")) {
        api::FrameSpec::Cameras cameras;
        cameras.all = *v == "all";
        std::stringstream s(cameras.all ? "" : *v);
        std::string item;
        while (std::getline(s, item, ',')) {
            char* end = nullptr;
            const long index = std::strtol(item.c_str(), &end, 10);
            if (item.empty() || *end || index < 0)
                throw SettingsError("photonfarm submit: --cameras takes all or indices like 0,2,5, not '" + *v + "'");
            cameras.indices.push_back(index);
        }
        frames.cameras = cameras;
        return frames;
    }
    if (auto v = args.value("--transforms")) {
        nlohmann::json j = nlohmann::json::parse(readFile(*v), nullptr, false);
        if (j.is_object() && j.contains("transforms")) j = j["transforms"];
        if (!j.is_array())
            throw SettingsError("photonfarm submit: --transforms " + *v +
                                " must hold a JSON array of 16-number arrays");
        try {
            return api::FrameSpec::fromJson({{"transforms", j}});
        } catch (const api::ContractError& e) {
            throw SettingsError("photonfarm submit: --transforms " + *v + ": " + e.what());
        }
    }
    if (auto v = args.value("--animation-frames")) {
        std::vector<double> parts;
        std::stringstream s(*v);
        std::string item;
        while (std::getline(s, item, ':')) {
            char* end = nullptr;
            parts.push_back(std::strtod(item.c_str(), &end));
            if (item.empty() || *end) parts.clear(), parts.resize(9);
        }
        if (parts.size() < 3 || parts.size() > 4)
            throw SettingsError("photonfarm submit: --animation-frames takes START:END:FPS[:INDEX], not '" + *v + "'");
        api::FrameSpec::Animation a;
        a.start = parts[0];
        a.end = parts[1];
        a.fps = parts[2];
        if (parts.size() == 4) a.index = int(parts[3]);
        frames.animation = a;
        return frames;
    }
    return std::nullopt;
}

// Only the settings the command line gave (validated first), so the server's own
// defaults and each frame's override apply to everything else.
nlohmann::json settingsJson(const Args& args) {
    const nlohmann::json given = settingsFrom(args).toJson(), defaults = RenderSettings{}.toJson();
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : given.items())
        if (!defaults.contains(key) || defaults[key] != value) out[key] = value;
    return out;
}

// The download of a finished frame, tried again (doubling from 250 ms) while the server
// is away or answers 5xx; a 4xx is final.
bool download(api::ServerClient& http, const std::string& path, const std::filesystem::path& file, const Clock& clock) {
    Backoff backoff(clock, {250, 4000});
    for (int attempt = 0; attempt < 5; ++attempt) {
        const api::Reply r = http.get(path);
        if (r.status == 200) {
            const std::filesystem::path tmp = file.string() + ".part";
            std::ofstream(tmp, std::ios::binary).write(r.body.data(), std::streamsize(r.body.size()));
            std::filesystem::rename(tmp, file);
            return true;
        }
        if (r.status >= 400 && r.status < 500) break;
        backoff.wait();
    }
    std::fprintf(stderr, "photonfarm submit: could not download %s\n", path.c_str());
    return false;
}

std::string frameFile(int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d.exr", frame);
    return name;
}

SubmitRequest parse(int argc, char** argv) {
    std::set<std::string> valued = settingValueFlags();
    valued.insert({"--server", "--token", "--priority", "--name", "--label", "--cameras", "--transforms",
                   "--animation-frames", "--output"});
    std::set<std::string> flags = settingBooleanFlags();
    flags.insert({"--wait", "--json"});
    const Args args(argc, argv, 2, valued, flags);
    if (args.positionals().size() != 1 || !args.value("--server"))
        throw SettingsError(std::string("photonfarm submit needs SCENE and --server URL\n") + kUsage);
    SubmitRequest r;
    r.url = *args.value("--server");
    const char* envToken = std::getenv("PHOTONFARM_CLIENT_TOKEN");
    r.token = args.value("--token").value_or(envToken ? envToken : "");
    r.scenePath = args.positionals()[0];
    r.wait = args.flag("--wait");
    r.json = args.flag("--json");
    r.output = args.value("--output");
    if (r.output && !r.wait) throw SettingsError("photonfarm submit: --output needs --wait");

    r.body.settings = settingsJson(args);
    if (args.value("--priority")) r.body.priority = int(args.integer("--priority", 0));
    r.body.name = args.value("--name");
    for (const auto& label : args.values("--label")) {
        const size_t eq = label.find('=');
        if (eq == std::string::npos || eq == 0) throw SettingsError("photonfarm submit: --label takes key=value");
        r.body.labels[label.substr(0, eq)] = label.substr(eq + 1);
    }
    r.frames = framesFrom(args);
    return r;
}

// The exit code of a refused scene upload: the scene's fault (3), the token's (2), or
// the server's (1).
int uploadFailure(const api::Reply& scene) {
    std::fprintf(stderr, "photonfarm submit: scene upload: %s\n", scene.describe().c_str());
    if (scene.status == 401 || scene.status == 403) return kExitUsage;
    return scene.status >= 400 && scene.status < 500 ? kExitScene : kExitFailure;
}

// Uploads the scene and creates the job or batch; an exit code when either is refused.
std::variant<Submission, int> submit(const SubmitRequest& request, api::ServerClient& http) {
    const SceneUpload upload = sceneUploadFor(request.scenePath);  // a .gltf goes with its files
    if (request.output) std::filesystem::create_directories(*request.output);
    const api::Reply scene = upload.parts.empty() ? http.uploadScene(upload.glb) : http.uploadScene(upload.parts);
    if (scene.status != 200 && scene.status != 201) return uploadFailure(scene);
    Submission s;
    s.sceneId = nlohmann::json::parse(scene.body).value("id", "");

    const nlohmann::json body = request.createBody(s.sceneId);
    Sha256 hash;
    hash.update(s.sceneId + "\n" + body.dump());
    const std::string& collection = request.batch() ? api::paths::kBatches : api::paths::kJobs;
    const api::Reply created = http.create(collection, body, "submit-" + hash.finishHex());
    if (created.status != 200 && created.status != 201) {
        std::fprintf(stderr, "photonfarm submit: %s\n", created.describe().c_str());
        return created.status >= 400 && created.status < 500 ? kExitUsage : kExitFailure;
    }
    s.replayed = created.status == 200;
    const nlohmann::json record = nlohmann::json::parse(created.body);
    if (request.batch()) {
        const api::Batch batch = api::Batch::fromJson(record);
        s.id = batch.id;
        s.self = batch.links.self;
        s.jobIds = batch.jobs.value_or(std::vector<std::string>{});
    } else {
        const api::Job job = api::Job::fromJson(record);
        s.id = job.id;
        s.self = job.links.self;
        s.jobIds = {job.id};
    }
    return s;
}

void printSubmitted(const SubmitRequest& request, const Submission& s) {
    const char* url = request.url.c_str();
    std::printf("%s %s%s: %zu frame(s), scene %s\n", request.batch() ? "batch" : "job", s.id.c_str(),
                s.replayed ? " (already submitted)" : "", s.jobIds.size(), s.sceneId.c_str());
    std::printf("  status  %s%s\n  events  %s%s/events\n", url, s.self.c_str(), url, s.self.c_str());
    if (request.batch())
        std::printf("  results %s%s/results\n  zip     %s%s/results.zip\n", url, s.self.c_str(), url, s.self.c_str());
    else std::printf("  result  %s%s/result.exr\n", url, s.self.c_str());
    std::fflush(stdout);
}

// Follows the events until the job or every frame is finished, downloading each done
// frame into --output; then reads the final word from the record (and the batch's
// results listing), which also covers a frame that finished before the stream began.
Outcome watch(const SubmitRequest& request, const Submission& s, api::ServerClient& http, const Clock& clock) {
    Outcome out;
    const bool batch = request.batch();
    auto downloads = connect(request.url, request.token);
    auto fetch = [&](int frame) {
        if (!request.output || out.files.count(frame)) return;
        const std::filesystem::path file =
            std::filesystem::path(*request.output) / (batch ? frameFile(frame) : "result.exr");
        if (download(*downloads, api::paths::jobResultExr(s.jobIds[size_t(frame)]), file, clock))
            out.files[frame] = file.string();
    };
    auto seen = [&](int frame, api::JobState state) {
        out.states[frame] = state;
        if (state == api::JobState::kDone) fetch(frame);
    };
    const api::Reply stream = http.follow(api::paths::events(s.self), [&](const api::SseEvent& e) {
        nlohmann::json data = nlohmann::json::parse(e.data, nullptr, false);
        if (!data.is_object()) return;
        const std::optional<api::EventType> type = api::parseEventType(e.type);
        if (batch && type == api::EventType::kFrame) {
            const std::optional<api::FrameEvent> f = api::FrameEvent::fromJson(data);
            if (!f || f->frame < 0 || f->frame >= int(s.jobIds.size())) return;
            if (!request.json)
                std::fprintf(stderr, "frame %d: %s\n", f->frame, std::string(api::toString(f->state)).c_str());
            seen(f->frame, f->state);
        } else if (batch && type == api::EventType::kProgress && !request.json) {
            std::fprintf(stderr, "batch %s: %s, %.0f%%\n", s.id.c_str(), data.value("state", "").c_str(),
                         100.0 * data.value("progress", 0.0));
        } else if (!batch && type == api::EventType::kState) {
            const std::optional<api::StateEvent> st = api::StateEvent::fromJson(data);
            if (!st) return;
            if (!request.json)
                std::fprintf(stderr, "job %s: %s\n", s.id.c_str(), std::string(api::toString(st->state)).c_str());
            seen(0, st->state);
        }
    }, clock);
    if (stream.status >= 400 && stream.status < 500)
        std::fprintf(stderr, "photonfarm submit: events: %s\n", stream.describe().c_str());
    const api::Reply final = http.get(s.self);
    if (stream.status != 200 || final.status != 200) {
        std::fprintf(stderr, "photonfarm submit: lost the server while waiting: %s\n", final.describe().c_str());
        out.code = kExitFailure;
        return out;
    }
    if (batch) {
        const api::Reply listing = http.get(s.self + "/results");
        if (listing.status == 200)
            for (const api::BatchResultFrame& f :
                 api::BatchResults::fromJson(nlohmann::json::parse(listing.body)).frames)
                seen(f.frame, f.state);
    } else {
        seen(0, api::Job::fromJson(nlohmann::json::parse(final.body)).state);
    }
    for (size_t i = 0; i < s.jobIds.size(); ++i) {
        auto state = out.states.find(int(i));
        if (state == out.states.end() || state->second != api::JobState::kDone ||
            (request.output && !out.files.count(int(i))))
            out.code = kExitFailure;
    }
    return out;
}

void report(const SubmitRequest& request, const Submission& s, const std::optional<Outcome>& outcome) {
    if (request.json) {
        nlohmann::json out = {{"scene", s.sceneId},
                              {request.batch() ? "batch" : "job", s.id},
                              {"url", request.url + s.self},
                              {"replayed", s.replayed},
                              {"frames", nlohmann::json::array()}};
        for (size_t i = 0; i < s.jobIds.size(); ++i) {
            nlohmann::json f = {{"frame", i}, {"job", s.jobIds[i]}};
            if (outcome) {
                auto state = outcome->states.find(int(i));
                f["state"] = state == outcome->states.end() ? "" : std::string(api::toString(state->second));
                if (auto file = outcome->files.find(int(i)); file != outcome->files.end()) f["file"] = file->second;
            }
            out["frames"].push_back(f);
        }
        if (outcome) out["exitCode"] = outcome->code;
        std::printf("%s\n", out.dump(2).c_str());
    } else if (outcome) {
        int done = 0;
        for (const auto& [frame, state] : outcome->states) done += state == api::JobState::kDone;
        std::printf("%d of %zu frame(s) done%s%s\n", done, s.jobIds.size(), request.output ? ", results in " : "",
                    request.output ? request.output->c_str() : "");
    }
}

}  // namespace

int submitCommand(int argc, char** argv) {
    if (wantsHelp(argc, argv, 2)) {
        std::fputs(kUsage, stdout);
        std::fputs(settingsUsage(), stdout);
        return kExitOk;
    }
    const SubmitRequest request = parse(argc, argv);
    auto http = connect(request.url, request.token);
    const std::variant<Submission, int> submitted = submit(request, *http);
    if (const int* code = std::get_if<int>(&submitted)) return *code;
    const Submission& s = std::get<Submission>(submitted);
    if (!request.json) printSubmitted(request, s);
    std::optional<Outcome> outcome;
    if (request.wait) outcome = watch(request, s, *http, steadyClock());
    report(request, s, outcome);
    return outcome ? outcome->code : kExitOk;
}

}  // namespace pf::cli
