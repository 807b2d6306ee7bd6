#include "render_settings.h"

#include <cmath>
#include <set>

#include "core/error.h"

namespace pf {
namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& why) {
    throw SettingsError("RenderSettings: /" + key + " " + why);
}

// Reads settings keys and remembers which were read, so leftovers are errors.
class Reader {
public:
    explicit Reader(const nlohmann::json& json) : m_json(json) {
        if (!json.is_object()) throw SettingsError("RenderSettings: settings must be a JSON object");
    }

    template <typename T>
    void integer(const char* key, T& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_number_integer() && !(v->is_number_float() && isWhole(v->get<double>())))
            refuse(key, "must be an integer, got " + v->dump());
        const double d = v->get<double>();
        if (d < static_cast<double>(std::numeric_limits<T>::min()) ||
            d > static_cast<double>(std::numeric_limits<T>::max()))
            refuse(key, "is out of range: " + v->dump());
        out = static_cast<T>(v->get<int64_t>());
    }

    template <typename T>
    void number(const char* key, T& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_number()) refuse(key, "must be a number, got " + v->dump());
        const double d = v->get<double>();
        if (!std::isfinite(d)) refuse(key, "must be finite");
        out = static_cast<T>(d);
    }

    void boolean(const char* key, bool& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_boolean()) refuse(key, "must be true or false, got " + v->dump());
        out = v->get<bool>();
    }

    void string(const char* key, std::string& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_string()) refuse(key, "must be a string, got " + v->dump());
        out = v->get<std::string>();
    }

    void rejectUnread() const {
        for (const auto& [key, value] : m_json.items())
            if (!m_read.count(key)) refuse(key, "is not a render setting");
    }

private:
    static bool isWhole(double d) { return std::isfinite(d) && d == std::floor(d); }
    const nlohmann::json* find(const char* key) {
        m_read.insert(key);
        auto it = m_json.find(key);
        return it == m_json.end() ? nullptr : &*it;
    }
    const nlohmann::json& m_json;
    std::set<std::string> m_read;
};

template <typename T>
void limit(const char* key, T value, T lo, T hi) {
    if (!(value >= lo && value <= hi))
        refuse(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                        std::to_string(value));
}

void oneOf(const char* key, const std::string& value, std::initializer_list<const char*> allowed) {
    std::string list;
    for (const char* a : allowed) {
        if (value == a) return;
        list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
    }
    refuse(key, "must be one of " + list + ", got \"" + value + "\"");
}

}  // namespace

RenderSettings RenderSettings::fromJson(const nlohmann::json& json) {
    RenderSettings s;
    Reader r(json);
    r.integer("width", s.width);
    r.integer("height", s.height);
    r.integer("passes", s.passes);
    r.number("timeLimit", s.timeLimit);
    r.integer("seed", s.seed);
    r.integer("camera", s.camera);
    r.integer("maxDepth", s.maxDepth);
    r.number("exposure", s.exposure);
    r.string("toneCurve", s.toneCurve);
    r.integer("photons", s.photons);
    r.string("photonMap", s.photonMap);
    r.string("estimator", s.estimator);
    r.integer("k", s.k);
    r.number("radius", s.radius);
    r.number("alpha", s.alpha);
    r.integer("finalGather", s.finalGather);
    r.boolean("coneFilter", s.coneFilter);
    r.string("causticMap", s.causticMap);
    r.number("targetError", s.targetError);
    r.integer("photonBounces", s.photonBounces);
    r.integer("causticPhotons", s.causticPhotons);
    r.number("gridCell", s.gridCell);
    r.rejectUnread();
    s.validate();
    return s;
}

nlohmann::json RenderSettings::toJson() const {
    return {{"width", width},         {"height", height},     {"passes", passes},
            {"timeLimit", timeLimit}, {"seed", seed},         {"camera", camera},
            {"maxDepth", maxDepth},   {"exposure", exposure}, {"toneCurve", toneCurve},
            {"photons", photons},     {"photonMap", photonMap}, {"estimator", estimator},
            {"k", k},                 {"radius", radius},     {"alpha", alpha},
            {"finalGather", finalGather}, {"coneFilter", coneFilter}, {"causticMap", causticMap},
            {"targetError", targetError}, {"photonBounces", photonBounces}, {"gridCell", gridCell},
            {"causticPhotons", causticPhotons}};
}

void RenderSettings::validate() const {
    limit("width", width, 1, 16384);
    limit("height", height, 1, 16384);
    limit("passes", passes, 1, 1000000);
    limit("timeLimit", timeLimit, 0.0, 604800.0);
    limit("camera", camera, -1, 65535);
    limit("maxDepth", maxDepth, 1, 64);
    limit("exposure", exposure, -20.0f, 20.0f);
    oneOf("toneCurve", toneCurve, {"clamp", "aces"});
    limit("photons", photons, 0, 1 << 26);
    oneOf("photonMap", photonMap, {"bitonic", "stencil", "counting"});
    oneOf("estimator", estimator, {"knn", "radius", "progressive"});
    limit("k", k, 1, 64);
    limit("radius", radius, 0.0, 1e30);
    limit("alpha", alpha, 0.05, 1.0);
    limit("finalGather", finalGather, 0, 64);
    oneOf("causticMap", causticMap, {"auto", "on", "off"});
    limit("targetError", targetError, 0.0, 1.0);
    limit("photonBounces", photonBounces, 1, 64);
    limit("causticPhotons", causticPhotons, 0, 1 << 26);
    limit("gridCell", gridCell, 0.0, 1e30);
}

}  // namespace pf
