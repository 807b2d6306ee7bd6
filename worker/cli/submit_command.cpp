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

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/scene_upload.h"
#include "cli/settings_flags.h"
#include "core/error.h"
#include "core/sha256.h"

namespace pf::cli {
namespace {

const char* kUsage =
    "usage: photonfarm submit SCENE.glb|SCENE.gltf --server URL [options]\n"
    "  --token T                  client token (PHOTONFARM_CLIENT_TOKEN)\n"
    "  --width N --passes N ...   the render settings flags of `photonfarm render`, --settings FILE.json\n"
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

// An error answer's message, or the status.
std::string describe(const httplib::Result& r) {
    if (!r) return "no answer from the server (" + httplib::to_string(r.error()) + ")";
    nlohmann::json j = nlohmann::json::parse(r->body, nullptr, false);
    if (j.is_object() && j.contains("error") && j["error"].is_object())
        return "HTTP " + std::to_string(r->status) + " " + j["error"].value("code", "") + ": " +
               j["error"].value("message", "");
    return "HTTP " + std::to_string(r->status);
}

std::unique_ptr<httplib::Client> connect(const std::string& url, const std::string& token) {
    auto c = std::make_unique<httplib::Client>(url);
    if (!c->is_valid()) throw SettingsError("photonfarm submit: --server " + url + " is not a usable URL");
    if (!token.empty()) c->set_bearer_token_auth(token.c_str());
    c->set_connection_timeout(5, 0);
    c->set_read_timeout(60, 0);
    c->set_write_timeout(60, 0);
    return c;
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

struct SseEvent {
    std::string id, type, data;
};

// Follows one event stream to its end, reconnecting with Last-Event-ID when the
// connection drops; onEvent sees every event once. Returns when the server ends the
// stream (the job or batch is finished) or, after repeated failures, false.
bool follow(httplib::Client& http, const std::string& path, const std::function<void(const SseEvent&)>& onEvent) {
    std::string lastId;
    int failures = 0;
    while (failures < 30) {
        std::string buffer;
        httplib::Headers headers;
        if (!lastId.empty()) headers.emplace("Last-Event-ID", lastId);
        auto r = http.Get(path, headers, [&](const char* data, size_t length) {
            buffer.append(data, length);
            size_t end;
            while ((end = buffer.find("\n\n")) != std::string::npos) {
                SseEvent e;
                std::stringstream block(buffer.substr(0, end));
                buffer.erase(0, end + 2);
                std::string line;
                while (std::getline(block, line)) {
                    if (line.rfind("id: ", 0) == 0) e.id = line.substr(4);
                    else if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
                    else if (line.rfind("data: ", 0) == 0) e.data += line.substr(6);
                }
                if (e.type.empty()) continue;  // a keep-alive comment
                if (!e.id.empty()) lastId = e.id;
                onEvent(e);
            }
            return true;
        });
        if (r && r->status == 200) return true;
        if (r && r->status >= 400 && r->status < 500) {
            std::fprintf(stderr, "photonfarm submit: events: %s\n", describe(r).c_str());
            return false;
        }
        ++failures;
        std::this_thread::sleep_for(std::chrono::milliseconds(std::min(250 * failures, 5000)));
    }
    return false;
}

bool download(httplib::Client& http, const std::string& path, const std::filesystem::path& file) {
    for (int attempt = 0; attempt < 5; ++attempt) {
        auto r = http.Get(path);
        if (r && r->status == 200) {
            const std::filesystem::path tmp = file.string() + ".part";
            std::ofstream(tmp, std::ios::binary).write(r->body.data(), std::streamsize(r->body.size()));
            std::filesystem::rename(tmp, file);
            return true;
        }
        if (r && r->status >= 400 && r->status < 500) break;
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
    for (int i = 2; i < argc; ++i)
        if (std::string(argv[i]) == "--help") {
            std::fputs(kUsage, stdout);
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
    auto scene = upload.parts.empty() ? http->Post("/api/v1/scenes", upload.glb, "application/octet-stream")
                                      : http->Post("/api/v1/scenes", upload.parts);
    if (!scene || (scene->status != 200 && scene->status != 201)) {
        std::fprintf(stderr, "photonfarm submit: scene upload: %s\n", describe(scene).c_str());
        return scene && scene->status >= 400 && scene->status < 500 && scene->status != 401 && scene->status != 403
                   ? kExitScene
                   : scene && (scene->status == 401 || scene->status == 403) ? kExitUsage : kExitFailure;
    }
    const std::string sceneId = nlohmann::json::parse(scene->body).value("id", "");
    body["scene"] = sceneId;

    Sha256 hash;
    hash.update(sceneId + "\n" + body.dump());
    const std::string key = hash.finishHex();
    const std::string collection = batch ? "/api/v1/batches" : "/api/v1/jobs";
    auto created = http->Post(collection, {{"Idempotency-Key", "submit-" + key}}, body.dump(), "application/json");
    if (!created || (created->status != 200 && created->status != 201)) {
        std::fprintf(stderr, "photonfarm submit: %s\n", describe(created).c_str());
        return created && created->status >= 400 && created->status < 500 ? kExitUsage : kExitFailure;
    }
    const nlohmann::json record = nlohmann::json::parse(created->body);
    const std::string id = record.value("id", "");
    const std::string self = collection + "/" + id;
    // frame → job id, in frame order (a lone job is frame 0).
    std::vector<std::string> jobIds;
    if (batch) jobIds = record["jobs"].get<std::vector<std::string>>();
    else jobIds = {id};
    if (!json) {
        std::printf("%s %s%s: %zu frame(s), scene %s\n", batch ? "batch" : "job", id.c_str(),
                    created->status == 200 ? " (already submitted)" : "", jobIds.size(), sceneId.c_str());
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
            if (download(*downloads, "/api/v1/jobs/" + jobIds[size_t(frame)] + "/result.exr", file))
                files[frame] = file.string();
        };
        const bool ended = follow(*http, self + "/events", [&](const SseEvent& e) {
            nlohmann::json data = nlohmann::json::parse(e.data, nullptr, false);
            if (!data.is_object()) return;
            if (batch && e.type == "frame") {
                const int frame = data.value("frame", -1);
                if (frame < 0 || frame >= int(jobIds.size())) return;
                states[frame] = data.value("state", "");
                if (!json) std::fprintf(stderr, "frame %d: %s\n", frame, states[frame].c_str());
                if (states[frame] == "done") fetch(frame);
            } else if (batch && e.type == "progress" && !json) {
                std::fprintf(stderr, "batch %s: %s, %.0f%%\n", id.c_str(), data.value("state", "").c_str(),
                             100.0 * data.value("progress", 0.0));
            } else if (!batch && e.type == "state") {
                states[0] = data.value("state", "");
                if (!json) std::fprintf(stderr, "job %s: %s\n", id.c_str(), states[0].c_str());
                if (states[0] == "done") fetch(0);
            }
        });
        // The final word is the record itself (a frame finished before we connected
        // is in the stream too, but this also covers a stream that could not be read).
        auto final = http->Get(self);
        if (!ended || !final || final->status != 200) {
            std::fprintf(stderr, "photonfarm submit: lost the server while waiting: %s\n", describe(final).c_str());
            return kExitFailure;
        }
        if (batch) {
            auto listing = http->Get(self + "/results");
            const nlohmann::json listed =
                listing && listing->status == 200 ? nlohmann::json::parse(listing->body) : nlohmann::json::object();
            if (listed.contains("frames"))
                for (const auto& f : listed["frames"]) {
                    const int frame = f.value("frame", 0);
                    states[frame] = f.value("state", "");
                    if (states[frame] == "done") fetch(frame);
                }
        } else {
            states[0] = nlohmann::json::parse(final->body).value("state", "");
            if (states[0] == "done") fetch(0);
        }
        for (size_t i = 0; i < jobIds.size(); ++i)
            if (states[int(i)] != "done" || (output && !files.count(int(i)))) code = kExitFailure;
    }
    if (json) {
        nlohmann::json out = {{"scene", sceneId}, {batch ? "batch" : "job", id}, {"url", url + self},
                              {"replayed", created->status == 200}, {"frames", nlohmann::json::array()}};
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
