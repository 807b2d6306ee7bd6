#include "api/render_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "common/error.h"

namespace pf {
namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& why) {
    throw SettingsError("RenderSettings: /" + key + " " + why);
}

// A camera pose must be a rotation and translation, optionally scaled uniformly (the
// renderer normalises ray directions, so a uniform scale changes nothing): a last row of
// (0, 0, 0, 1) and a 3x3 part with orthogonal columns of one length and a positive
// determinant. Empty when it is; else why not.
std::string rigidProblem(const std::array<double, 16>& m) {
    for (size_t i = 0; i < 16; ++i)
        if (!std::isfinite(m[i])) return "element " + std::to_string(i) + " is not finite";
    auto column = [&](int c) { return std::array<double, 3>{m[4 * c], m[4 * c + 1], m[4 * c + 2]}; };
    auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    const double scale = std::max({std::abs(m[12]), std::abs(m[13]), std::abs(m[14]), 1.0});
    if (std::abs(m[3]) > 1e-6 || std::abs(m[7]) > 1e-6 || std::abs(m[11]) > 1e-6 ||
        std::abs(m[15] - 1.0) > 1e-6 * scale)
        return "must have a last row of (0, 0, 0, 1) (elements 3, 7, 11, 15): a projective matrix is no camera pose";
    const std::array<std::array<double, 3>, 3> c = {column(0), column(1), column(2)};
    const double lengths[3] = {std::sqrt(dot(c[0], c[0])), std::sqrt(dot(c[1], c[1])), std::sqrt(dot(c[2], c[2]))};
    const double longest = std::max({lengths[0], lengths[1], lengths[2]});
    if (!(std::min({lengths[0], lengths[1], lengths[2]}) > 1e-9 * std::max(longest, 1e-300)) || !(longest > 1e-12))
        return "is singular: a column of its 3x3 part has length 0";
    constexpr double kTolerance = 1e-4;  // float-precision exports stay well inside
    for (int i = 0; i < 3; ++i) {
        if (std::abs(lengths[i] / longest - 1.0) > kTolerance)
            return "scales its axes unequally (column lengths " + std::to_string(lengths[0]) + ", " +
                   std::to_string(lengths[1]) + ", " + std::to_string(lengths[2]) +
                   "): only a rotation, a translation and a uniform scale are allowed";
        for (int j = i + 1; j < 3; ++j)
            if (std::abs(dot(c[i], c[j])) / (lengths[i] * lengths[j]) > kTolerance)
                return "is sheared (columns " + std::to_string(i) + " and " + std::to_string(j) +
                       " are not orthogonal): only a rotation, a translation and a uniform scale are allowed";
    }
    const double det = c[0][0] * (c[1][1] * c[2][2] - c[2][1] * c[1][2]) -
                       c[1][0] * (c[0][1] * c[2][2] - c[2][1] * c[0][2]) +
                       c[2][0] * (c[0][1] * c[1][2] - c[1][1] * c[0][2]);
    if (det < 0) return "mirrors (negative determinant): a camera pose is a rotation, not a reflection";
    return "";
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

    // A number, or null / absent for "not set".
    void optionalNumber(const char* key, std::optional<double>& out) {
        const nlohmann::json* v = find(key);
        if (!v || v->is_null()) return;
        double d = 0.0;
        number(key, d);
        out = d;
    }

    // An array of exactly 16 finite numbers, or null / absent.
    void matrix(const char* key, std::optional<std::array<double, 16>>& out) {
        const nlohmann::json* v = find(key);
        if (!v || v->is_null()) return;
        if (!v->is_array()) refuse(key, "must be an array of 16 numbers, got " + v->dump());
        if (v->size() != 16)
            refuse(key, "must have 16 numbers (a column-major 4x4 matrix), got " + std::to_string(v->size()));
        std::array<double, 16> m{};
        for (size_t i = 0; i < 16; ++i) {
            const nlohmann::json& e = (*v)[i];
            if (!e.is_number())
                refuse(std::string(key) + "/" + std::to_string(i), "must be a number, got " + e.dump());
            m[i] = e.get<double>();
        }
        out = m;
    }

    // An integer, or the string "auto" for `autoValue`.
    void integerOrAuto(const char* key, int& out, int autoValue) {
        const nlohmann::json* v = find(key);
        if (v && v->is_string()) {
            if (*v != "auto") refuse(key, "must be an integer or \"auto\", got " + v->dump());
            out = autoValue;
            return;
        }
        integer(key, out);
        if (v && out < 0) refuse(key, "must be a count of at least 0 or \"auto\", got " + v->dump());
    }

    void boolean(const char* key, bool& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_boolean()) refuse(key, "must be true or false, got " + v->dump());
        out = v->get<bool>();
    }

    // A string naming one of E's values (api/setting_enums.h), read under E's key.
    void text(const char* key, std::string& out) {
        const nlohmann::json* v = find(key);
        if (!v) return;
        if (!v->is_string()) refuse(key, "must be a string, got " + v->dump());
        out = v->get<std::string>();
    }
    template <class E>
    void choice(E& out) {
        const std::string key(SettingEnum<E>::kKey);
        const nlohmann::json* v = find(key.c_str());
        if (!v) return;
        if (!v->is_string()) refuse(key, "must be a string, got " + v->dump());
        out = settingNamed<E>(v->get<std::string>());
    }

    // An array of E's names (api/setting_enums.h), each at most once, read under E's key.
    template <class E>
    void choices(std::vector<E>& out) {
        const std::string key(SettingEnum<E>::kKey);
        const nlohmann::json* v = find(key.c_str());
        if (!v) return;
        if (!v->is_array()) refuse(key, "must be an array of names, got " + v->dump());
        out.clear();
        for (size_t i = 0; i < v->size(); ++i) {
            const nlohmann::json& e = (*v)[i];
            const std::string at = key + "/" + std::to_string(i);
            if (!e.is_string()) refuse(at, "must be a string, got " + e.dump());
            const std::optional<E> value = parseSetting<E>(e.get<std::string>());
            if (!value) {
                std::string list;
                for (const std::string& n : settingNames<E>()) list += (list.empty() ? "\"" : ", \"") + n + "\"";
                refuse(at, "must be one of " + list + ", got " + e.dump());
            }
            if (std::find(out.begin(), out.end(), *value) != out.end()) refuse(at, "repeats " + e.dump());
            out.push_back(*value);
        }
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
    r.choice(s.toneCurve);
    r.integerOrAuto("photons", s.photons, kAutoPhotons);
    r.choice(s.photonMap);
    r.choice(s.estimator);
    r.integer("k", s.k);
    r.number("radius", s.radius);
    r.number("alpha", s.alpha);
    r.integer("finalGather", s.finalGather);
    r.boolean("coneFilter", s.coneFilter);
    r.choice(s.causticMap);
    r.choice(s.emissionGuide);
    r.choice(s.cameraConnections);
    r.number("targetError", s.targetError);
    r.integer("photonBounces", s.photonBounces);
    r.integerOrAuto("causticPhotons", s.causticPhotons, kAutoPhotons);
    r.number("gridCell", s.gridCell);
    r.integerOrAuto("eyeSamplesPerMap", s.eyeSamplesPerMap, kAutoPhotons);
    r.optionalNumber("time", s.time);
    r.integer("animation", s.animation);
    r.matrix("cameraTransform", s.cameraTransform);
    r.optionalNumber("yfov", s.yfov);
    r.choices(s.renderPasses);
    r.text("environment", s.environment);
    r.number("environmentStrength", s.environmentStrength);
    r.number("environmentRotation", s.environmentRotation);
    r.rejectUnread();
    s.validate();
    return s;
}

namespace {

nlohmann::json countOrAuto(int count) {
    return count == RenderSettings::kAutoPhotons ? nlohmann::json("auto") : nlohmann::json(count);
}

template <class E>
nlohmann::json nameOf(E value) {
    return std::string(toString(value));
}

}  // namespace

nlohmann::json RenderSettings::toJson() const {
    nlohmann::json j = {{"width", width},         {"height", height},     {"passes", passes},
            {"timeLimit", timeLimit}, {"seed", seed},         {"camera", camera},
            {"maxDepth", maxDepth},   {"exposure", exposure}, {"toneCurve", nameOf(toneCurve)},
            {"photons", countOrAuto(photons)}, {"photonMap", nameOf(photonMap)}, {"estimator", nameOf(estimator)},
            {"k", k},                 {"radius", radius},     {"alpha", alpha},
            {"finalGather", finalGather}, {"coneFilter", coneFilter}, {"causticMap", nameOf(causticMap)},
            {"emissionGuide", nameOf(emissionGuide)}, {"cameraConnections", nameOf(cameraConnections)},
            {"targetError", targetError}, {"photonBounces", photonBounces}, {"gridCell", gridCell},
            {"causticPhotons", countOrAuto(causticPhotons)}, {"animation", animation},
            {"eyeSamplesPerMap", countOrAuto(eyeSamplesPerMap)},
            {"environment", environment}, {"environmentStrength", environmentStrength},
            {"environmentRotation", environmentRotation}};
    if (time) j["time"] = *time;
    if (cameraTransform) j["cameraTransform"] = *cameraTransform;
    if (yfov) j["yfov"] = *yfov;
    j["renderPasses"] = nlohmann::json::array();
    for (RenderPass p : renderPasses) j["renderPasses"].push_back(nameOf(p));
    return j;
}

std::optional<std::array<double, 3>> RenderSettings::environmentColour() const {
    // A colour is digits, signs, points, exponents, spaces and commas; a file name with
    // a comma and a letter in it is a file.
    if (environment.find(',') == std::string::npos ||
        environment.find_first_not_of("0123456789+-.eE, ") != std::string::npos)
        return std::nullopt;
    std::array<double, 3> c{};
    size_t start = 0, n = 0;
    for (size_t end = 0; end <= environment.size(); ++end) {
        if (end < environment.size() && environment[end] != ',') continue;
        const std::string part = environment.substr(start, end - start);
        char* stop = nullptr;
        const double v = std::strtod(part.c_str(), &stop);
        const bool blank = part.find_first_not_of(' ') == std::string::npos;
        if (n >= 3 || blank || *stop != '\0' || !std::isfinite(v) || v < 0)
            refuse("environment", "a colour must be three finite numbers >= 0, r,g,b; got \"" + environment + "\"");
        c[n++] = v;
        start = end + 1;
    }
    if (n != 3) refuse("environment", "a colour must be three finite numbers >= 0, r,g,b; got \"" + environment + "\"");
    return c;
}

bool RenderSettings::wants(RenderPass pass) const {
    return std::find(renderPasses.begin(), renderPasses.end(), pass) != renderPasses.end();
}

int RenderSettings::mostPhotonsPerPass() const {
    if (photons != kAutoPhotons) return photons;
    const int64_t twice = 2 * int64_t(width) * height;
    return int(std::clamp<int64_t>(twice, 4096, int64_t(1) << 22));
}

void RenderSettings::validate() const {
    limit("width", width, 1, 16384);
    limit("height", height, 1, 16384);
    limit("passes", passes, 1, 1000000);
    limit("timeLimit", timeLimit, 0.0, 604800.0);
    limit("camera", camera, -1, 65535);
    limit("maxDepth", maxDepth, 1, 64);
    limit("exposure", exposure, -20.0f, 20.0f);
    if (photons != kAutoPhotons) limit("photons", photons, 0, 1 << 26);
    limit("k", k, 1, 64);
    limit("radius", radius, 0.0, 1e30);
    limit("alpha", alpha, 0.05, 1.0);
    limit("finalGather", finalGather, 0, 64);
    limit("targetError", targetError, 0.0, 1.0);
    limit("photonBounces", photonBounces, 1, 64);
    if (causticPhotons != kAutoPhotons) limit("causticPhotons", causticPhotons, 0, 1 << 26);
    limit("gridCell", gridCell, 0.0, 1e30);
    if (eyeSamplesPerMap != kAutoPhotons) limit("eyeSamplesPerMap", eyeSamplesPerMap, 1, 16);
    if (time) {
        if (!std::isfinite(*time)) refuse("time", "must be finite");
        limit("time", *time, 0.0, 1e9);
    }
    limit("animation", animation, -1, 65535);
    if (environment.size() > 4096) refuse("environment", "must be at most 4096 characters");
    (void)environmentColour();  // refuses a malformed colour
    limit("environmentStrength", environmentStrength, 0.0, 1e6);
    limit("environmentRotation", environmentRotation, -3600.0, 3600.0);
    if (cameraTransform) {
        const std::string problem = rigidProblem(*cameraTransform);
        if (!problem.empty()) refuse("cameraTransform", problem);
    }
    if (yfov) {
        if (!std::isfinite(*yfov)) refuse("yfov", "must be finite");
        limit("yfov", *yfov, 0.001, 3.1);
    }
}

}  // namespace pf
