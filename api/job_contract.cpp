#include "api/job_contract.h"

#include <cmath>
#include <span>

#include "api/events.h"
#include "api/paths.h"

namespace pf::api {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail(ErrorCode code, const std::string& pointer, const std::string& message, Json details = nullptr) {
    if (details.is_null()) details = {{"pointer", pointer}};
    throw ContractError(code, pointer, message, std::move(details));
}

// The fields of one JSON object at a pointer: refuses the fields the schema does not
// name (all of them at once) and reads each named one strictly.
class Fields {
public:
    Fields(const Json& j, std::string at, std::span<const std::string_view> known) : m_j(j), m_at(std::move(at)) {
        if (!j.is_object()) fail(ErrorCode::kWrongType, m_at, where() + " must be an object");
        Json unknown = Json::array();
        for (const auto& [key, value] : j.items()) {
            bool named = false;
            for (std::string_view k : known) named = named || key == k;
            if (!named) unknown.push_back(m_at + "/" + key);
        }
        if (!unknown.empty())
            fail(ErrorCode::kUnknownField, m_at, "unknown field(s): " + unknown.dump(), {{"fields", unknown}});
    }

    std::string pointer(const char* key) const { return m_at + "/" + key; }
    // The value, or nullptr where it is absent or null.
    const Json* find(const char* key) const {
        auto it = m_j.find(key);
        return it == m_j.end() || it->is_null() ? nullptr : &*it;
    }
    const Json& required(const char* key) const {
        const Json* v = find(key);
        if (!v) fail(ErrorCode::kMissingField, pointer(key), pointer(key) + " is required");
        return *v;
    }
    bool has(const char* key) const { return m_j.contains(key); }
    // The value as it is, null included (has(key) first).
    const Json& raw(const char* key) const { return m_j.at(key); }

    std::optional<std::string> text(const char* key, size_t maxLength = std::string::npos) const {
        const Json* v = find(key);
        if (!v) return std::nullopt;
        if (!v->is_string()) fail(ErrorCode::kWrongType, pointer(key), pointer(key) + " must be a string");
        std::string s = v->get<std::string>();
        if (s.size() > maxLength)
            fail(ErrorCode::kOutOfRange, pointer(key), pointer(key) + " is longer than " + std::to_string(maxLength));
        return s;
    }
    std::string requiredText(const char* key) const {
        required(key);
        return *text(key);
    }
    std::optional<int64_t> integer(const char* key, int64_t lo = INT64_MIN, int64_t hi = INT64_MAX) const {
        const Json* v = find(key);
        if (!v) return std::nullopt;
        if (!v->is_number_integer()) fail(ErrorCode::kWrongType, pointer(key), pointer(key) + " must be an integer");
        const int64_t i = v->get<int64_t>();
        if (i < lo || i > hi)
            fail(ErrorCode::kOutOfRange, pointer(key),
                 pointer(key) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return i;
    }
    int64_t requiredInteger(const char* key) const {
        required(key);
        return *integer(key);
    }
    std::optional<double> number(const char* key) const {
        const Json* v = find(key);
        return v ? std::optional<double>(finite(*v, pointer(key))) : std::nullopt;
    }
    double requiredNumber(const char* key) const { return finite(required(key), pointer(key)); }
    std::optional<bool> boolean(const char* key) const {
        const Json* v = find(key);
        if (!v) return std::nullopt;
        if (!v->is_boolean()) fail(ErrorCode::kWrongType, pointer(key), pointer(key) + " must be a boolean");
        return v->get<bool>();
    }
    bool requiredBoolean(const char* key) const {
        required(key);
        return *boolean(key);
    }
    static double finite(const Json& v, const std::string& pointer) {
        if (!v.is_number()) fail(ErrorCode::kWrongType, pointer, pointer + " must be a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(ErrorCode::kOutOfRange, pointer, pointer + " must be finite");
        return d;
    }

private:
    std::string where() const { return m_at.empty() ? "the body" : m_at; }
    const Json& m_j;
    std::string m_at;
};

Json orNull(const std::optional<std::string>& v) { return v ? Json(*v) : Json(); }
template <class T>
Json orNull(const std::optional<T>& v) {
    return v ? Json(*v) : Json();
}

JobState jobState(const Fields& f, const char* key) {
    const std::string name = f.requiredText(key);
    if (auto s = parseJobState(name)) return *s;
    fail(ErrorCode::kOutOfRange, f.pointer(key), f.pointer(key) + " is no job state: " + name);
}

BatchState batchState(const Fields& f, const char* key) {
    const std::string name = f.requiredText(key);
    if (auto s = parseBatchState(name)) return *s;
    fail(ErrorCode::kOutOfRange, f.pointer(key), f.pointer(key) + " is no batch state: " + name);
}

std::vector<std::string> strings(const Json& j, const std::string& pointer) {
    if (!j.is_array()) fail(ErrorCode::kWrongType, pointer, pointer + " must be an array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < j.size(); ++i) {
        if (!j[i].is_string())
            fail(ErrorCode::kWrongType, pointer + "/" + std::to_string(i),
                 pointer + "/" + std::to_string(i) + " must be a string");
        out.push_back(j[i].get<std::string>());
    }
    return out;
}

const Json& object(const Json& j, const std::string& pointer) {
    if (!j.is_object()) fail(ErrorCode::kWrongType, pointer, pointer + " must be an object");
    return j;
}

void readCommon(CreateCommon& c, const Fields& f) {
    c.scene = f.text("scene", kMaxSceneIdLength).value_or("");
    if (c.scene.empty()) fail(ErrorCode::kMissingField, "/scene", "/scene is required");
    // Settings of the wrong type are invalid settings, like anything else wrong in them.
    if (f.has("settings")) {
        if (!f.raw("settings").is_object())
            fail(ErrorCode::kInvalidSettings, "/settings", "/settings must be an object (RenderSettings)");
        c.settings = f.raw("settings");
    }
    if (auto p = f.integer("priority", kMinPriority, kMaxPriority)) c.priority = int(*p);
    c.name = f.text("name", kMaxNameLength);
    if (const Json* labels = f.find("labels")) c.labels = labelsFromJson(*labels, "/labels");
}

void writeCommon(const CreateCommon& c, Json& out) {
    out["scene"] = c.scene;
    out["settings"] = c.settings;
    if (c.priority) out["priority"] = *c.priority;
    if (c.name) out["name"] = *c.name;
    if (!c.labels.empty()) out["labels"] = c.labels;
}

}  // namespace

ContractError::ContractError(ErrorCode code, std::string pointer, const std::string& message, nlohmann::json details,
                             SourceLocation where)
    : WireError(message, where), m_code(code), m_pointer(std::move(pointer)), m_details(std::move(details)) {}

int ContractError::httpStatus() const {
    switch (m_code) {
        case ErrorCode::kOutOfRange:
        case ErrorCode::kInvalidLabel:
        case ErrorCode::kTooManyLabels: return 422;
        default: return 400;
    }
}

bool isLabelKey(std::string_view key) {
    if (key.empty() || key.size() > kMaxLabelKey) return false;
    for (char c : key)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
              c == '/' || c == '-'))
            return false;
    return true;
}

Labels labelsFromJson(const nlohmann::json& j, const std::string& at) {
    if (j.is_null()) return {};
    if (!j.is_object()) fail(ErrorCode::kWrongType, at, at + " must be an object of strings");
    if (j.size() > kMaxLabels)
        fail(ErrorCode::kTooManyLabels, at, "at most " + std::to_string(kMaxLabels) + " labels",
             {{"pointer", at}, {"limit", kMaxLabels}});
    Labels out;
    for (const auto& [key, value] : j.items()) {
        const std::string pointer = at + "/" + key.substr(0, 80);
        if (!value.is_string()) fail(ErrorCode::kWrongType, pointer, pointer + " must be a string");
        if (!isLabelKey(key)) fail(ErrorCode::kInvalidLabel, pointer, "label keys are 1 to 63 of A-Z a-z 0-9 . _ / -");
        if (value.get<std::string>().size() > kMaxLabelValue)
            fail(ErrorCode::kInvalidLabel, pointer, pointer + " is longer than " + std::to_string(kMaxLabelValue));
        out[key] = value.get<std::string>();
    }
    return out;
}

// ---- FrameSpec ----

nlohmann::json FrameSpec::toJson() const {
    if (cameras) return {{"cameras", cameras->all ? Json("all") : Json(cameras->indices)}};
    if (transforms) return {{"transforms", *transforms}};
    Json a = Json::object();
    if (animation) {
        if (animation->start) a["start"] = *animation->start;
        if (animation->end) a["end"] = *animation->end;
        a["fps"] = animation->fps;
        if (animation->index) a["index"] = *animation->index;
    }
    return {{"animation", a}};
}

FrameSpec FrameSpec::fromJson(const nlohmann::json& j, const std::string& at) {
    if (!j.is_object() || j.size() != 1)
        fail(ErrorCode::kInvalidFrames, at,
             at + " must be exactly one of {\"cameras\": ...}, {\"transforms\": ...}, {\"animation\": ...}");
    FrameSpec out;
    if (auto it = j.find("cameras"); it != j.end()) {
        const std::string pointer = at + "/cameras";
        Cameras c;
        if (it->is_string() && *it == "all") {
            c.all = true;
        } else {
            if (!it->is_array())
                fail(ErrorCode::kWrongType, pointer, pointer + " must be \"all\" or an array of camera indices");
            for (size_t i = 0; i < it->size(); ++i) {
                const std::string p = pointer + "/" + std::to_string(i);
                if (!(*it)[i].is_number_integer()) fail(ErrorCode::kWrongType, p, p + " must be an integer");
                c.indices.push_back((*it)[i].get<int64_t>());
            }
        }
        out.cameras = c;
        return out;
    }
    if (auto it = j.find("transforms"); it != j.end()) {
        const std::string pointer = at + "/transforms";
        if (!it->is_array()) fail(ErrorCode::kWrongType, pointer, pointer + " must be an array of 16-number matrices");
        std::vector<Transform> list;
        for (size_t i = 0; i < it->size(); ++i) {
            const Json& m = (*it)[i];
            const std::string p = pointer + "/" + std::to_string(i);
            if (!m.is_array() || m.size() != 16)
                fail(ErrorCode::kWrongType, p, p + " must be 16 numbers (column-major camera-to-world)");
            Transform t{};
            for (size_t k = 0; k < 16; ++k) t[k] = Fields::finite(m[k], p + "/" + std::to_string(k));
            list.push_back(t);
        }
        out.transforms = std::move(list);
        return out;
    }
    if (auto it = j.find("animation"); it != j.end()) {
        const std::string pointer = at + "/animation";
        if (!it->is_object()) fail(ErrorCode::kWrongType, pointer, pointer + " must be {start, end, fps, index}");
        const Fields f(*it, pointer, Animation::kFields);
        Animation a;
        a.fps = f.requiredNumber("fps");
        if (auto index = f.integer("index", -1, kMaxAnimationIndex)) a.index = int(*index);
        a.start = f.number("start");
        a.end = f.number("end");
        out.animation = a;
        return out;
    }
    fail(ErrorCode::kInvalidFrames, at, at + " must have cameras, transforms or animation");
}

// ---- JobCreate, BatchCreate ----

nlohmann::json JobCreate::toJson() const {
    Json out = Json::object();
    writeCommon(*this, out);
    if (interactive) out["interactive"] = *interactive;
    return out;
}

JobCreate JobCreate::fromJson(const nlohmann::json& j) {
    const Fields f(j, "", kFields);
    JobCreate c;
    readCommon(c, f);
    // Present means a boolean: null is not "absent" here.
    if (f.has("interactive")) {
        if (!f.raw("interactive").is_boolean())
            fail(ErrorCode::kWrongType, "/interactive", "/interactive must be a boolean");
        c.interactive = f.raw("interactive").get<bool>();
    }
    return c;
}

nlohmann::json BatchCreate::toJson() const {
    Json out = Json::object();
    writeCommon(*this, out);
    out["frames"] = frames.toJson();
    return out;
}

BatchCreate BatchCreate::fromJson(const nlohmann::json& j) {
    const Fields f(j, "", kFields);
    BatchCreate c;
    readCommon(c, f);
    if (!f.has("frames")) fail(ErrorCode::kMissingField, "/frames", "/frames is required");
    c.frames = FrameSpec::fromJson(f.raw("frames"), "/frames");
    return c;
}

// ---- Job ----

JobLinks JobLinks::of(const std::string& jobId) {
    JobLinks l;
    l.self = paths::job(jobId);
    l.events = paths::events(l.self);
    return l;
}

nlohmann::json JobLinks::toJson() const {
    Json out = {{"self", self}, {"events", events}};
    if (camera) out["camera"] = *camera;
    if (frame) out["frame"] = *frame;
    if (preview) out["preview"] = *preview;
    if (resultExr) out["resultExr"] = *resultExr;
    if (resultPng) out["resultPng"] = *resultPng;
    return out;
}

JobLinks JobLinks::fromJson(const nlohmann::json& j, const std::string& at) {
    const Fields f(j, at, kFields);
    JobLinks l;
    l.self = f.requiredText("self");
    l.events = f.requiredText("events");
    l.camera = f.text("camera");
    l.frame = f.text("frame");
    l.preview = f.text("preview");
    l.resultExr = f.text("resultExr");
    l.resultPng = f.text("resultPng");
    return l;
}

nlohmann::json Job::toJson() const {
    Json out = {
        {"id", id},
        {"name", name},
        {"scene", scene},
        {"owner", owner},
        {"state", std::string(toString(state))},
        {"priority", priority},
        {"settings", settings},
        {"passes", passes},
        {"passesTotal", passesTotal},
        {"samplesPerPixel", samplesPerPixel},
        {"photonsPerPass", orNull(photonsPerPass)},
        {"checkpointPasses", checkpointPasses},
        {"failures", failures},
        {"elapsedSeconds", elapsedSeconds},
        {"createdAt", createdAt},
        {"worker", orNull(worker)},
        {"error", orNull(error)},
        {"errorEstimate", orNull(errorEstimate)},
        {"warnings", warnings},
        {"labels", Json(labels)},
        {"batch", orNull(batch)},
        {"frame", orNull(frame)},
        {"interactive", interactive},
        {"links", links.toJson()},
    };
    if (camera) out["camera"] = camera->toJson();
    if (view) out["view"] = *view;
    return out;
}

Job Job::fromJson(const nlohmann::json& j) {
    const Fields f(j, "", kFields);
    Job o;
    o.id = f.requiredText("id");
    o.name = f.requiredText("name");
    o.scene = f.requiredText("scene");
    o.owner = f.requiredText("owner");
    o.state = jobState(f, "state");
    o.priority = int(f.requiredInteger("priority"));
    o.settings = object(f.required("settings"), "/settings");
    o.passes = int(f.requiredInteger("passes"));
    o.passesTotal = int(f.requiredInteger("passesTotal"));
    o.samplesPerPixel = int(f.requiredInteger("samplesPerPixel"));
    o.photonsPerPass = f.integer("photonsPerPass");
    o.checkpointPasses = int(f.requiredInteger("checkpointPasses"));
    o.failures = int(f.requiredInteger("failures"));
    o.elapsedSeconds = f.requiredNumber("elapsedSeconds");
    o.createdAt = f.requiredInteger("createdAt");
    o.worker = f.text("worker");
    o.error = f.text("error");
    o.errorEstimate = f.number("errorEstimate");
    o.warnings = strings(f.required("warnings"), "/warnings");
    o.labels = labelsFromJson(f.required("labels"), "/labels");
    o.batch = f.text("batch");
    if (auto frame = f.integer("frame")) o.frame = int(*frame);
    o.interactive = f.requiredBoolean("interactive");
    if (const Json* camera = f.find("camera")) o.camera = InteractiveCamera::fromJson(*camera);
    if (f.has("view")) o.view = f.raw("view");
    o.links = JobLinks::fromJson(f.required("links"));
    return o;
}

// ---- Batch ----

BatchLinks BatchLinks::of(const std::string& batchId) {
    BatchLinks l;
    l.self = paths::batch(batchId);
    l.events = paths::events(l.self);
    l.results = l.self + "/results";
    l.zip = l.self + "/results.zip";
    l.jobs = paths::kJobs + "?batch=" + batchId;
    return l;
}

nlohmann::json BatchLinks::toJson() const {
    return {{"self", self}, {"events", events}, {"results", results}, {"zip", zip}, {"jobs", jobs}};
}

BatchLinks BatchLinks::fromJson(const nlohmann::json& j, const std::string& at) {
    const Fields f(j, at, kFields);
    return {f.requiredText("self"), f.requiredText("events"), f.requiredText("results"), f.requiredText("zip"),
            f.requiredText("jobs")};
}

nlohmann::json Batch::toJson() const {
    Json out = {
        {"id", id},
        {"name", name},
        {"scene", scene},
        {"state", std::string(toString(state))},
        {"priority", priority},
        {"labels", Json(labels)},
        {"owner", owner},
        {"settings", settings},
        {"frames", frames},
        {"counts", jobStateCounts(counts)},
        {"passes", passes},
        {"passesTotal", passesTotal},
        {"progress", progress},
        {"elapsedSeconds", elapsedSeconds},
        {"createdAt", createdAt},
        {"cancelledAt", orNull(cancelledAt)},
        {"links", links.toJson()},
    };
    if (jobs) out["jobs"] = *jobs;
    return out;
}

Batch Batch::fromJson(const nlohmann::json& j) {
    const Fields f(j, "", kFields);
    Batch o;
    o.id = f.requiredText("id");
    o.name = f.requiredText("name");
    o.scene = f.requiredText("scene");
    o.state = batchState(f, "state");
    o.priority = int(f.requiredInteger("priority"));
    o.labels = labelsFromJson(f.required("labels"), "/labels");
    o.owner = f.requiredText("owner");
    o.settings = object(f.required("settings"), "/settings");
    o.frames = int(f.requiredInteger("frames"));
    if (const Json* jobs = f.find("jobs")) o.jobs = strings(*jobs, "/jobs");
    const Json& counts = object(f.required("counts"), "/counts");
    for (const auto& [name, n] : counts.items()) {
        const std::string pointer = "/counts/" + name;
        const std::optional<JobState> s = parseJobState(name);
        if (!s)
            fail(ErrorCode::kUnknownField, pointer, "unknown field(s): [\"" + pointer + "\"]", {{"fields", {pointer}}});
        if (!n.is_number_integer()) fail(ErrorCode::kWrongType, pointer, pointer + " must be an integer");
        o.counts[*s] = n.get<int>();
    }
    o.passes = f.requiredInteger("passes");
    o.passesTotal = f.requiredInteger("passesTotal");
    o.progress = f.requiredNumber("progress");
    o.elapsedSeconds = f.requiredNumber("elapsedSeconds");
    o.createdAt = f.requiredInteger("createdAt");
    o.cancelledAt = f.integer("cancelledAt");
    o.links = BatchLinks::fromJson(f.required("links"));
    return o;
}

// ---- BatchResults ----

nlohmann::json BatchResultFrame::toJson() const {
    return {{"frame", frame},       {"job", job}, {"state", std::string(toString(state))}, {"name", name},
            {"resultExr", orNull(resultExr)}, {"resultPng", orNull(resultPng)}};
}

BatchResultFrame BatchResultFrame::fromJson(const nlohmann::json& j, const std::string& at) {
    const Fields f(j, at, kFields);
    BatchResultFrame o;
    o.frame = int(f.requiredInteger("frame"));
    o.job = f.requiredText("job");
    o.state = jobState(f, "state");
    o.name = f.requiredText("name");
    o.resultExr = f.text("resultExr");
    o.resultPng = f.text("resultPng");
    return o;
}

nlohmann::json BatchResults::toJson() const {
    Json list = Json::array();
    for (const auto& frame : frames) list.push_back(frame.toJson());
    return {{"batch", batch}, {"state", std::string(toString(state))}, {"frames", list}, {"zip", zip}};
}

BatchResults BatchResults::fromJson(const nlohmann::json& j) {
    const Fields f(j, "", kFields);
    BatchResults o;
    o.batch = f.requiredText("batch");
    o.state = batchState(f, "state");
    o.zip = f.requiredText("zip");
    const Json& list = f.required("frames");
    if (!list.is_array()) fail(ErrorCode::kWrongType, "/frames", "/frames must be an array");
    for (size_t i = 0; i < list.size(); ++i)
        o.frames.push_back(BatchResultFrame::fromJson(list[i], "/frames/" + std::to_string(i)));
    return o;
}

}  // namespace pf::api
