// photonfarm submit SCENE --server URL [options]: upload a scene to a photonfarm server
// (a .gltf with its files) and queue it as one job, or as a batch of frames (--cameras,
// --transforms, --animation-frames); with --wait, follow the job's or batch's
// server-sent events (reconnecting with Last-Event-ID) and download each finished frame
// into --output.
// The idempotency key is the hash of the scene id and the request body, so running the
// same command again answers the same job or batch instead of queueing a second one.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/client/server_client.h"
#include "api/events.h"
#include "api/paths.h"
#include "cli/commands.h"
#include "cli/scene_upload.h"
#include "cli/settings_flags.h"
#include "common/args.h"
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

// The frames flag as the API's `frames` object; null: no frames flag (one job).
nlohmann::json framesFrom(const Args& args) {
    int given = 0;
    for (const char* f : {"--cameras", "--transforms", "--animation-frames"}) given += args.value(f) ? 1 : 0;
    if (given > 1) throw SettingsError("photonfarm submit: give one of --cameras, --transforms, --animation-frames");
    if (auto v = args.value("--cameras")) {
        if (*v == "all") return {{"cameras", "all"}};
        nlohmann::json list = nlohmann::json::array();
        std::stringstream s(*v);
        std::string item;
        while (std::getline(s, item, ',')) {
            char* end = nullptr;
            const long index = std::strtol(item.c_str(), &end, 10);
            if (item.empty() || *end || index < 0)
                throw SettingsError("photonfarm submit: --cameras takes all or indices like 0,2,5, not '" + *v + "'");
            list.push_back(index);
        }
        return {{"cameras", list}};
    }
    if (auto v = args.value("--transforms")) {
        nlohmann::json j = nlohmann::json::parse(readFile(*v), nullptr, false);
        if (j.is_object() && j.contains("transforms")) j = j["transforms"];
        if (!j.is_array())
            throw SettingsError("photonfarm submit: --transforms " + *v + " must hold a JSON array of 16-number arrays");
        return {{"transforms", j}};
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
        nlohmann::json a = {{"start", parts[0]}, {"end", parts[1]}, {"fps", parts[2]}};
        if (parts.size() == 4) a["index"] = int(parts[3]);
        return {{"animation", a}};
    }
    return nullptr;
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

bool download(api::ServerClient& http, const std::string& path, const std::filesystem::path& file) {
    for (int attempt = 0; attempt < 5; ++attempt) {
        const api::Reply r = http.get(path);
        if (r.status == 200) {
            const std::filesystem::path tmp = file.string() + ".part";
            std::ofstream(tmp, std::ios::binary).write(r.body.data(), std::streamsize(r.body.size()));
            std::filesystem::rename(tmp, file);
            return true;
        }
        if (r.status >= 400 && r.status < 500) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(250 << attempt));
    }
    std::fprintf(stderr, "photonfarm submit: could not download %s\n", path.c_str());
    return false;
}

std::string frameFile(int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d.exr", frame);
    return name;
}

}  // namespace

int submitCommand(int argc, char** argv) {
    if (wantsHelp(argc, argv, 2)) {
        std::fputs(kUsage, stdout);
        std::fputs(settingsUsage(), stdout);
        return kExitOk;
    }
    std::set<std::string> valued = settingValueFlags();
    valued.insert({"--server", "--token", "--priority", "--name", "--label", "--cameras", "--transforms",
                   "--animation-frames", "--output"});
    std::set<std::string> flags = settingBooleanFlags();
    flags.insert({"--wait", "--json"});
    const Args args(argc, argv, 2, valued, flags);
    if (args.positionals().size() != 1 || !args.value("--server"))
        throw SettingsError(std::string("photonfarm submit needs SCENE and --server URL\n") + kUsage);
    const std::string url = *args.value("--server");
    const char* envToken = std::getenv("PHOTONFARM_CLIENT_TOKEN");
    const std::string token = args.value("--token").value_or(envToken ? envToken : "");
    const bool wait = args.flag("--wait"), json = args.flag("--json");
    const std::optional<std::string> output = args.value("--output");
    if (output && !wait) throw SettingsError("photonfarm submit: --output needs --wait");

    nlohmann::json body = {{"settings", settingsJson(args)}};
    if (args.value("--priority")) body["priority"] = args.integer("--priority", 0);
    if (auto name = args.value("--name")) body["name"] = *name;
    nlohmann::json labels = nlohmann::json::object();
    for (const auto& label : args.values("--label")) {
        const size_t eq = label.find('=');
        if (eq == std::string::npos || eq == 0) throw SettingsError("photonfarm submit: --label takes key=value");
        labels[label.substr(0, eq)] = label.substr(eq + 1);
    }
    if (!labels.empty()) body["labels"] = labels;
    const nlohmann::json frames = framesFrom(args);
    const bool batch = !frames.is_null();
    if (batch) body["frames"] = frames;
    const SceneUpload upload = sceneUploadFor(args.positionals()[0]);  // a .gltf goes with its files
    if (output) std::filesystem::create_directories(*output);

    auto http = connect(url, token);
    const api::Reply scene = upload.parts.empty() ? http->uploadScene(upload.glb) : http->uploadScene(upload.parts);
    if (scene.status != 200 && scene.status != 201) {
        std::fprintf(stderr, "photonfarm submit: scene upload: %s\n", scene.describe().c_str());
        return scene.status >= 400 && scene.status < 500 && scene.status != 401 && scene.status != 403 ? kExitScene
               : scene.status == 401 || scene.status == 403                                      ? kExitUsage
                                                                                                 : kExitFailure;
    }
    const std::string sceneId = nlohmann::json::parse(scene.body).value("id", "");
    body["scene"] = sceneId;

    Sha256 hash;
    hash.update(sceneId + "\n" + body.dump());
    const std::string key = hash.finishHex();
    const std::string& collection = batch ? api::paths::kBatches : api::paths::kJobs;
    const api::Reply created = http->create(collection, body, "submit-" + key);
    if (created.status != 200 && created.status != 201) {
        std::fprintf(stderr, "photonfarm submit: %s\n", created.describe().c_str());
        return created.status >= 400 && created.status < 500 ? kExitUsage : kExitFailure;
    }
    const nlohmann::json record = nlohmann::json::parse(created.body);
    const std::string id = record.value("id", "");
    const std::string self = api::paths::item(collection, id);
    // frame → job id, in frame order (a lone job is frame 0).
    std::vector<std::string> jobIds;
    if (batch) jobIds = record["jobs"].get<std::vector<std::string>>();
    else jobIds = {id};
    if (!json) {
        std::printf("%s %s%s: %zu frame(s), scene %s\n", batch ? "batch" : "job", id.c_str(),
                    created.status == 200 ? " (already submitted)" : "", jobIds.size(), sceneId.c_str());
        std::printf("  status  %s%s\n  events  %s%s/events\n", url.c_str(), self.c_str(), url.c_str(), self.c_str());
        if (batch) std::printf("  results %s%s/results\n  zip     %s%s/results.zip\n", url.c_str(), self.c_str(), url.c_str(), self.c_str());
        else std::printf("  result  %s%s/result.exr\n", url.c_str(), self.c_str());
        std::fflush(stdout);
    }

    std::map<int, std::string> states;  // frame → last state seen
    std::map<int, std::string> files;   // frame → downloaded file
    int code = kExitOk;
    if (wait) {
        auto downloads = connect(url, token);
        auto fetch = [&](int frame) {
            if (!output || files.count(frame)) return;
            const std::filesystem::path file = std::filesystem::path(*output) / (batch ? frameFile(frame) : "result.exr");
            if (download(*downloads, api::paths::jobResultExr(jobIds[size_t(frame)]), file))
                files[frame] = file.string();
        };
        const api::Reply stream = http->follow(api::paths::events(self), [&](const api::SseEvent& e) {
            nlohmann::json data = nlohmann::json::parse(e.data, nullptr, false);
            if (!data.is_object()) return;
            const std::optional<api::EventType> type = api::parseEventType(e.type);
            if (batch && type == api::EventType::kFrame) {
                const std::optional<api::FrameEvent> f = api::FrameEvent::fromJson(data);
                if (!f || f->frame < 0 || f->frame >= int(jobIds.size())) return;
                states[f->frame] = std::string(api::toString(f->state));
                if (!json) std::fprintf(stderr, "frame %d: %s\n", f->frame, states[f->frame].c_str());
                if (f->state == api::JobState::kDone) fetch(f->frame);
            } else if (batch && type == api::EventType::kProgress && !json) {
                std::fprintf(stderr, "batch %s: %s, %.0f%%\n", id.c_str(), data.value("state", "").c_str(),
                             100.0 * data.value("progress", 0.0));
            } else if (!batch && type == api::EventType::kState) {
                const std::optional<api::StateEvent> s = api::StateEvent::fromJson(data);
                if (!s) return;
                states[0] = std::string(api::toString(s->state));
                if (!json) std::fprintf(stderr, "job %s: %s\n", id.c_str(), states[0].c_str());
                if (s->state == api::JobState::kDone) fetch(0);
            }
        });
        if (stream.status >= 400 && stream.status < 500)
            std::fprintf(stderr, "photonfarm submit: events: %s\n", stream.describe().c_str());
        const bool ended = stream.status == 200;
        // The final word is the record itself (a frame finished before we connected
        // is in the stream too, but this also covers a stream that could not be read).
        const api::Reply final = http->get(self);
        if (!ended || final.status != 200) {
            std::fprintf(stderr, "photonfarm submit: lost the server while waiting: %s\n", final.describe().c_str());
            return kExitFailure;
        }
        if (batch) {
            const api::Reply listing = http->get(self + "/results");
            const nlohmann::json listed =
                listing.status == 200 ? nlohmann::json::parse(listing.body) : nlohmann::json::object();
            if (listed.contains("frames"))
                for (const auto& f : listed["frames"]) {
                    const int frame = f.value("frame", 0);
                    states[frame] = f.value("state", "");
                    if (states[frame] == "done") fetch(frame);
                }
        } else {
            states[0] = nlohmann::json::parse(final.body).value("state", "");
            if (states[0] == "done") fetch(0);
        }
        for (size_t i = 0; i < jobIds.size(); ++i)
            if (states[int(i)] != "done" || (output && !files.count(int(i)))) code = kExitFailure;
    }
    if (json) {
        nlohmann::json out = {{"scene", sceneId}, {batch ? "batch" : "job", id}, {"url", url + self},
                              {"replayed", created.status == 200}, {"frames", nlohmann::json::array()}};
        for (size_t i = 0; i < jobIds.size(); ++i) {
            nlohmann::json f = {{"frame", i}, {"job", jobIds[i]}};
            if (wait) f["state"] = states[int(i)];
            if (files.count(int(i))) f["file"] = files[int(i)];
            out["frames"].push_back(f);
        }
        if (wait) out["exitCode"] = code;
        std::printf("%s\n", out.dump(2).c_str());
    } else if (wait) {
        int done = 0;
        for (const auto& [frame, state] : states) done += state == "done";
        std::printf("%d of %zu frame(s) done%s%s\n", done, jobIds.size(), output ? ", results in " : "",
                    output ? output->c_str() : "");
    }
    return code;
}

}  // namespace pf::cli
