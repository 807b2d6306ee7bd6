#include "handlers/api_error.h"

#include <cerrno>
#include <cstdlib>

namespace pf::server {

nlohmann::json errorBody(ErrorCode code, const std::string& message, const nlohmann::json& details) {
    return {{"error", {{"code", std::string(api::toString(code))}, {"message", message}, {"details", details}}}};
}

void sendError(httplib::Response& res, int status, ErrorCode code, const std::string& message,
               const nlohmann::json& details) {
    res.status = status;
    // Messages may quote request bytes that are not UTF-8: replaced, never a throw.
    res.set_content(errorBody(code, message, details).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                    "application/json");
}

void sendJson(httplib::Response& res, int status, const nlohmann::json& body) {
    res.status = status;
    res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

nlohmann::json parseJsonObject(const httplib::Request& req) {
    nlohmann::json body;
    try {
        body = nlohmann::json::parse(req.body);
    } catch (const nlohmann::json::exception& e) {
        throw ApiError(400, ErrorCode::kInvalidJson, std::string("request body is not JSON: ") + e.what());
    }
    if (!body.is_object()) throw ApiError(400, ErrorCode::kInvalidJson, "request body must be a JSON object");
    return body;
}

void rejectUnknownFields(const nlohmann::json& body, std::initializer_list<const char*> allowed) {
    nlohmann::json unknown = nlohmann::json::array();
    for (const auto& [key, value] : body.items()) {
        bool known = false;
        for (const char* a : allowed) known = known || key == a;
        if (!known) unknown.push_back("/" + key);
    }
    if (!unknown.empty())
        throw ApiError(400, ErrorCode::kUnknownField, "unknown field(s): " + unknown.dump(), {{"fields", unknown}});
}

int intField(const nlohmann::json& body, const char* key, int fallback, int lo, int hi) {
    auto it = body.find(key);
    if (it == body.end() || it->is_null()) return fallback;
    if (!it->is_number_integer())
        throw ApiError(400, ErrorCode::kWrongType, std::string("/") + key + " must be an integer",
                       {{"pointer", std::string("/") + key}});
    const int64_t v = it->get<int64_t>();
    if (v < lo || v > hi)
        throw ApiError(422, ErrorCode::kOutOfRange,
                       std::string("/") + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                       {{"pointer", std::string("/") + key}});
    return int(v);
}

std::string stringField(const nlohmann::json& body, const char* key, const std::string& fallback, size_t maxLength) {
    auto it = body.find(key);
    if (it == body.end() || it->is_null()) return fallback;
    if (!it->is_string())
        throw ApiError(400, ErrorCode::kWrongType, std::string("/") + key + " must be a string",
                       {{"pointer", std::string("/") + key}});
    std::string s = it->get<std::string>();
    if (s.size() > maxLength)
        throw ApiError(422, ErrorCode::kOutOfRange,
                       std::string("/") + key + " is longer than " + std::to_string(maxLength),
                       {{"pointer", std::string("/") + key}});
    return s;
}

int queryInt(const httplib::Request& req, const char* key, int fallback, int lo, int hi) {
    if (!req.has_param(key)) return fallback;
    const std::string text = req.get_param_value(key);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end || errno || v < lo || v > hi)
        throw ApiError(400, ErrorCode::kInvalidParameter,
                       std::string("query parameter ") + key + " must be an integer in [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]",
                       {{"parameter", key}});
    return int(v);
}

}  // namespace pf::server
